// The program on hostile files: a config that is a device or a FIFO is a config error (exit 2,
// no hang, no abort); a log on /dev/full is refused before the motors are enabled (exit 1).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "platform/program_harness.hpp"

namespace {

using namespace std::chrono_literals;
using namespace fftest::program;

class ProgramHostile : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!programBuilt()) GTEST_SKIP() << "footfollow not built at " << programPath();
  }
};

TEST_F(ProgramHostile, DeviceOrFifoConfigIsAConfigError) {
  const std::string fifo = scratchDir("hostile") + "/config.fifo";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {std::string("/dev/zero"), std::string("/dev/urandom"), fifo}) {
    Child c = spawnWithConfig(path, "hostile_cfg");
    EXPECT_EQ(waitExit(c, 30s), 2) << path;  // -1 = hung, 134 = aborted
    const std::string err = slurp(c.err_path);
    EXPECT_NE(err.find(path + ": not a regular file"), std::string::npos) << err;
  }
  ::unlink(fifo.c_str());
}

TEST_F(ProgramHostile, LogOnDevFullStopsBeforeDriving) {
  const std::string cfg = scratchDir("hostile") + "/full.toml";
  std::ofstream(cfg) << "[log]\ncsv_path = \"/dev/full\"\n";
  Child c = spawn({"--sim", "--config", cfg, "--duration", "5"}, "hostile_full");
  EXPECT_EQ(waitExit(c, 60s), 1);
  const std::string err = slurp(c.err_path);
  EXPECT_NE(err.find("cannot write log '/dev/full': No space left on device"), std::string::npos) << err;
  EXPECT_EQ(err.find("control loop at"), std::string::npos) << err;  // the threads never started
}

}  // namespace
