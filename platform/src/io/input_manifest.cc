#include "io/input_manifest.h"

#include <map>

namespace bis::host {

void store_manifest(const InputManifest& manifest,
                    bis::v1::Provenance* provenance) {
  provenance->clear_inputs();
  for (const auto& item : manifest) {
    auto* out = provenance->add_inputs();
    out->set_what(item.what);
    out->set_value(item.value);
  }
}

InputManifest stored_manifest(const bis::v1::Provenance& provenance) {
  InputManifest out;
  for (const auto& item : provenance.inputs())
    out.push_back({item.what(), item.value()});
  return out;
}

std::string manifest_text(const InputManifest& manifest) {
  std::string out;
  for (const auto& item : manifest) out += item.what + "\t" + item.value + "\n";
  return out;
}

bool parse_manifest(const std::string& text, InputManifest* manifest) {
  manifest->clear();
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) return false;
    const std::string line = text.substr(start, end - start);
    const size_t tab = line.find('\t');
    if (tab == std::string::npos) return false;
    manifest->push_back({line.substr(0, tab), line.substr(tab + 1)});
    start = end + 1;
  }
  return true;
}

const std::string* find_input(const InputManifest& manifest,
                              const std::string& what) {
  for (const auto& item : manifest)
    if (item.what == what) return &item.value;
  return nullptr;
}

std::string manifest_change(const InputManifest& before,
                            const InputManifest& now, bool shared_only) {
  std::map<std::string, std::string> old;
  for (const auto& item : before) old[item.what] = item.value;
  std::vector<std::string> changes;
  for (const auto& item : now) {
    const auto it = old.find(item.what);
    if (it == old.end()) {
      if (!shared_only) changes.push_back(item.what + ": new");
      continue;
    }
    if (it->second != item.value)
      changes.push_back(item.what + ": " + it->second + ", now " + item.value);
    old.erase(it);
  }
  if (!shared_only)
    for (const auto& item : before)
      if (old.count(item.what)) changes.push_back(item.what + ": gone");
  if (changes.empty()) return "";
  std::string line = changes.front();
  if (changes.size() > 1)
    line += " (and " + std::to_string(changes.size() - 1) + " more)";
  return line;
}

}  // namespace bis::host
