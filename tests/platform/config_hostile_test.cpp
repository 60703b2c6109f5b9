// Hostile config input: files that are not regular files or too large, and texts that reach
// undefined behaviour in toml++ 3.3.0 (an assumption in parse_key(), __builtin_unreachable in
// is_non_ascii_horizontal_whitespace()). Each must give an error naming the file, not a crash.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "footfollow/platform/config.hpp"
#include "footfollow/platform/config_bytes.hpp"

namespace ff::platform {
namespace {

std::string errorOf(std::string_view text) {
  auto r = parseConfig(text, "t.toml");
  EXPECT_FALSE(r.has_value()) << text;
  return r ? std::string() : r.error().message;
}
std::string loadError(const std::string& path) {
  auto r = loadConfig(path);
  EXPECT_FALSE(r.has_value()) << path;
  return r ? std::string() : r.error().message;
}
std::string tempPath(const std::string& name) { return ::testing::TempDir() + "ff_hostile_" + std::to_string(::getpid()) + "_" + name; }
void writeFile(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST(ConfigFile, DevicesAreNotRegularFiles) {
  for (const char* dev : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    const std::string e = loadError(dev);
    EXPECT_NE(e.find(dev), std::string::npos) << e;
    EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  }
}

TEST(ConfigFile, FifoIsRefusedWithoutBlocking) {
  const std::string fifo = tempPath("fifo");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string e = loadError(fifo);  // no writer: opening it blocking would hang here
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  ::unlink(fifo.c_str());
}

TEST(ConfigFile, DirectoryIsNotAnEmptyConfig) {
  const std::string e = loadError(::testing::TempDir());
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
}

TEST(ConfigFile, MissingFileSaysSo) {
  const std::string e = loadError(tempPath("missing.toml"));
  EXPECT_NE(e.find("cannot open config file"), std::string::npos) << e;
}

TEST(ConfigFile, SizeCapIsOneMiB) {
  const std::string p = tempPath("big.toml");
  std::string text = "# " + std::string(kMaxConfigFileBytes - 3, 'x') + "\n";  // exactly the cap: accepted
  ASSERT_EQ(text.size(), kMaxConfigFileBytes);
  writeFile(p, text);
  EXPECT_TRUE(loadConfig(p).has_value());
  writeFile(p, text + "\n");
  const std::string e = loadError(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("larger than 1 MiB"), std::string::npos) << e;
  ::unlink(p.c_str());
}

TEST(ConfigFile, ByteErrorNamesFileLineAndColumn) {
  const std::string p = tempPath("accent.toml");
  writeFile(p, "[camera]\nwidth_px = 320\xc2\xa1\n");
  const std::string e = loadError(p);
  EXPECT_NE(e.find(p + ":2:15: non-ASCII"), std::string::npos) << e;
  ::unlink(p.c_str());
}

// The two crash inputs of toml++ 3.3.0 and their neighbours: errors, never a crash.
TEST(ConfigBytes, TableHeaderWithoutKeyIsRejected) {
  for (const char* t : {"[#]", "[ #]", "[[#]]", "[\t=]", "[\n", "[[ ,]]", "[camera]\n[.]", "[ \"a\" ]\n[!x]"}) {
    const std::string e = errorOf(t);
    EXPECT_NE(e.find("table header must start with a key"), std::string::npos) << t << " -> " << e;
  }
  EXPECT_NE(errorOf("[]").find("TOML syntax error"), std::string::npos);  // toml++ reports this one itself
}

TEST(ConfigBytes, NonAsciiOutsideStringsAndCommentsIsRejected) {
  for (const char* t : {"\xcf\xbb", "\xc3\xa9 = 1", "[camera]\nwidth_px = 320\xc2\xa1", "[camera\xe3\x80\x80]", "a = \xc2\xa0 1",
                        "[camera]\nfps = 3\xef\xbc\x90", "a = 1979-05-27T07:32:00\xc2\xa0", "\xef\xbb\xbf\xef\xbb\xbf"}) {
    const std::string e = errorOf(t);
    EXPECT_NE(e.find("non-ASCII character outside a string or comment"), std::string::npos) << t << " -> " << e;
  }
  EXPECT_NE(errorOf("[camera]\nwidth_px = 320\xc2\xa1").find("t.toml:2:15:"), std::string::npos);
}

TEST(ConfigBytes, QuotesInsideABareValueDoNotOpenAString) {
  // toml++ scans a number or date up to whitespace, ']', '}', ',' or '#': the accent is code.
  for (const char* t : {"a = -\"\"\"\"\" \xcf\xbb", "a = 1\"\xc3\xa9\"", "a = 1.\"\xc3\xa9\"", "a = [1'\xc3\xa9']"})
    EXPECT_NE(errorOf(t).find("non-ASCII"), std::string::npos) << t;
}

TEST(ConfigBytes, OtherToml333AssumptionsAreRejected) {
  EXPECT_NE(errorOf("a = [}]").find("mismatched bracket"), std::string::npos);
  EXPECT_NE(errorOf("a = [1,\n }]").find("mismatched bracket"), std::string::npos);
  EXPECT_NE(errorOf("a = {b = [1}").find("mismatched bracket"), std::string::npos);
  EXPECT_NE(errorOf("a = 1979-05-27 1\n").find("a date followed by a space and one digit"), std::string::npos);
  EXPECT_NE(errorOf("a = \"\"\"\\\xc3\xa9\"\"\"").find("backslash"), std::string::npos);
  EXPECT_NE(errorOf("a = \"\"\"x\\\n  \n \xc3\xa9\"\"\"").find("backslash"), std::string::npos);
  EXPECT_NE(errorOf("a = \"\"\"x\\  \xc3\xa9\"\"\"").find("backslash"), std::string::npos);
  EXPECT_NE(errorOf(std::string(300, '[').insert(0, "a = ")).find("nested too deep"), std::string::npos);
}

TEST(ConfigBytes, ControlCharactersAndBadUtf8AreRejected) {
  for (std::string_view t : {std::string_view("a = 1\x01"), std::string_view("# \x7f"), std::string_view("a = \"\x1b\""),
                             std::string_view("a = 1\0", 6), std::string_view("a = 1\f")})
    EXPECT_NE(errorOf(t).find("control character"), std::string::npos) << t;
  for (const char* t : {"# \xc3", "# \xc0\xaf", "a = \"\xed\xa0\x80\"", "# \xf4\x90\x80\x80", "# \xe0\x80\xaf", "a = '\xff'", "# \x80"})
    EXPECT_NE(errorOf(t).find("invalid UTF-8"), std::string::npos) << t;
}

TEST(ConfigBytes, Utf8InStringsAndCommentsIsAccepted) {
  auto r = parseConfig("\xef\xbb\xbf# caf\xc3\xa9 \xf0\x9f\x98\x80\n[camera] # \xc3\xbc\ndevice = \"/dev/vid\xc3\xa9o0\"\n"
                       "[log]\ncsv_path = '''\n/tmp/\xc3\xa9t\xc3\xa9.csv'''\n",
                       "t.toml");
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->camera.device, "/dev/vid\xc3\xa9o0");
  EXPECT_EQ(r->log.csv_path, "/tmp/\xc3\xa9t\xc3\xa9.csv");
}

TEST(ConfigBytes, ValidTomlPassesTheCheck) {
  const char* ok[] = {
      "a = [[1, 2], [3]]\n[t]\nb = { c = [\"]\", '}'], d = 1 }\n[[arr]]\nx = 1\n",
      "a = \"\"\"q \"\" \"\"\"\"\n[b]\nc = '''it's'''\n[\"quoted . key\"]\n['lit']\n[a.\"b\".c]\n",
      "d = 1979-05-27 07:32:00\ne = [\n  1, # c\n  [2],\n]\n[x] # \xc3\xa9\n",
      "s = \"\"\"a\\\n   b \\u00e9\"\"\"\nt = \"\\\"[#]\"\n",
      "x = -1_000.5e+3\ny = 0x1F\nz = inf\nw = true\r\n",
  };
  for (const char* t : ok) EXPECT_FALSE(checkConfigBytes(t).has_value()) << t << " at " << checkConfigBytes(t)->line;
}

TEST(ConfigBytes, TheRobotsConfigFilesPass) {
  for (const char* f : {"/platform/config/robot.toml", "/platform/config/sim-robot.toml"}) {
    std::ifstream in(std::string(FF_SOURCE_DIR) + f, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(text.empty()) << f;
    EXPECT_FALSE(checkConfigBytes(text).has_value()) << f;
  }
}

}  // namespace
}  // namespace ff::platform
