// describeConfig() and configKeys(): the key listing of `footfollow --print-config-keys`, and
// the generated section of docs/config.md (--markdown), both from the schema.
#include <string>

#include "footfollow/platform/config.hpp"
#include "footfollow/platform/config_schema.hpp"

namespace ff::platform {
namespace {

std::string section(const std::string& key) { return key.substr(0, key.find('.')); }

// A Markdown table cell: '|' escaped.
std::string cell(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += "\\|";
    else out += ch;
  }
  return out;
}

}  // namespace

void describeConfig(std::FILE* out, bool markdown) {
  std::string last;
  for (const KeyInfo& k : configSchema()) {
    const std::string sec = section(k.key);
    if (!markdown) {
      std::fprintf(out, "%s  %s  default %s  (%s)  %s\n", k.key.c_str(), keyTypeName(k.type), k.def.c_str(),
                   rangeText(k).c_str(), k.spec.doc);
      continue;
    }
    if (sec != last) {
      std::fprintf(out, "%s### [%s]\n\n| key | type | unit | default | allowed | meaning |\n| --- | --- | --- | --- | --- | --- |\n",
                   last.empty() ? "" : "\n", sec.c_str());
      last = sec;
    }
    std::fprintf(out, "| `%s` | %s | %s | `%s` | %s | %s |\n", k.key.c_str(), keyTypeName(k.type), cell(k.spec.unit).c_str(),
                 cell(k.def).c_str(), cell(rangeText(k)).c_str(), cell(k.spec.doc).c_str());
  }
}

std::vector<std::string> configKeys() {
  std::vector<std::string> keys;
  for (const KeyInfo& k : configSchema()) keys.push_back(k.key);
  return keys;
}

}  // namespace ff::platform
