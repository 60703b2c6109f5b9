// ff_include_check: fails when a source file includes something its layer must not see.
//
//   ff_include_check --root DIR --scan REL... --forbid NAME=REGEX... [--include-root REL...]
//                    [--transitive] [--expect N]
//
// Every *.hpp/*.cpp/*.h under the --scan folders (relative to --root) is read; each #include
// spelling (with its <> or "") is matched against the --forbid rules (ECMAScript regex, searched).
// --transitive: quoted includes found next to the including file or under an --include-root are
// followed, so a header that pulls in a forbidden one is caught with the chain that leads there.
// Prints one line per violation (file:line chain); exit 0 iff the count is --expect
// (default 0). Host tool for ctest; not part of any product.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

struct Rule {
  std::string name;
  std::regex re;
};

struct Options {
  fs::path root;
  std::vector<std::string> scan, include_roots;
  std::vector<Rule> rules;
  bool transitive = false;
  long expect = 0;
};

struct Include {
  int line = 0;
  std::string spelling;  // e.g. <chrono> or "footfollow/core/image.hpp"
};

bool isSource(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".hpp" || e == ".cpp" || e == ".h";
}

std::vector<Include> readIncludes(const fs::path& file) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"][^>"]+[>"]))");
  std::vector<Include> out;
  std::ifstream in(file);
  std::string text;
  int n = 0;
  std::smatch m;
  while (std::getline(in, text)) {
    ++n;
    if (std::regex_search(text, m, kInclude)) out.push_back({n, m[1].str()});
  }
  return out;
}

class Checker {
 public:
  explicit Checker(const Options& o) : o_(o) {}

  // Checks one scanned file; returns its violations.
  long check(const fs::path& file) {
    std::vector<std::string> found;
    std::set<fs::path> seen{file};
    walk(file, rel(file), seen, found);
    for (const auto& f : found) std::printf("%s\n", f.c_str());
    return static_cast<long>(found.size());
  }

 private:
  void walk(const fs::path& file, const std::string& chain, std::set<fs::path>& seen, std::vector<std::string>& found) {
    for (const Include& inc : readIncludes(file)) {
      const std::string where = chain + ":" + std::to_string(inc.line);
      bool forbidden = false;
      for (const Rule& r : o_.rules) {
        if (!std::regex_search(inc.spelling, r.re)) continue;
        found.push_back(where + ": includes " + inc.spelling + " (" + r.name + ")");
        forbidden = true;
      }
      // The first forbidden step of a chain is the finding: do not follow it further.
      if (forbidden || !o_.transitive || inc.spelling.front() != '"') continue;
      const fs::path next = resolve(file, inc.spelling.substr(1, inc.spelling.size() - 2));
      if (next.empty() || !seen.insert(next).second) continue;
      walk(next, where + " -> " + rel(next), seen, found);
    }
  }

  [[nodiscard]] fs::path resolve(const fs::path& from, const std::string& name) const {
    std::vector<fs::path> candidates{from.parent_path() / name};
    for (const auto& r : o_.include_roots) candidates.push_back(o_.root / r / name);
    for (const auto& c : candidates) {
      std::error_code ec;
      if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c);
    }
    return {};
  }

  [[nodiscard]] std::string rel(const fs::path& p) const { return fs::relative(p, o_.root).generic_string(); }

  const Options& o_;
};

bool parse(int argc, char** argv, Options& o) {
  std::vector<std::string>* list = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--transitive") { o.transitive = true; list = nullptr; continue; }
    if ((a == "--root" || a == "--expect") && i + 1 < argc) {
      if (a == "--root") o.root = fs::weakly_canonical(argv[++i]);
      else o.expect = std::stol(argv[++i]);
      list = nullptr;
      continue;
    }
    if (a == "--scan") { list = &o.scan; continue; }
    if (a == "--include-root") { list = &o.include_roots; continue; }
    if (a == "--forbid") { list = nullptr; o.rules.push_back({}); continue; }
    if (list != nullptr) { list->push_back(a); continue; }
    if (!o.rules.empty() && o.rules.back().name.empty()) {
      const auto eq = a.find('=');
      if (eq == std::string::npos) return false;
      o.rules.back().name = a.substr(0, eq);
      o.rules.back().re = std::regex(a.substr(eq + 1));
      continue;
    }
    std::fprintf(stderr, "ff_include_check: unexpected argument '%s'\n", a.c_str());
    return false;
  }
  return !o.root.empty() && !o.scan.empty() && !o.rules.empty();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr, "usage: ff_include_check --root DIR --scan REL... --forbid NAME=REGEX... "
                         "[--include-root REL...] [--transitive] [--expect N]\n");
    return 2;
  }
  Checker checker(o);
  long violations = 0, files = 0;
  std::map<std::string, fs::path> sorted;  // stable output order
  for (const auto& s : o.scan) {
    std::error_code ec;
    for (fs::recursive_directory_iterator it(o.root / s, ec), end; it != end; it.increment(ec)) {
      if (it->is_regular_file() && isSource(it->path())) sorted[it->path().generic_string()] = it->path();
    }
    if (ec) {
      std::fprintf(stderr, "ff_include_check: cannot read '%s': %s\n", (o.root / s).string().c_str(), ec.message().c_str());
      return 2;
    }
  }
  for (const auto& [name, path] : sorted) {
    violations += checker.check(fs::weakly_canonical(path));
    ++files;
  }
  std::printf("%ld files checked, %ld violations (expected %ld)\n", files, violations, o.expect);
  if (files == 0) return 1;
  return violations == o.expect ? 0 : 1;
}
