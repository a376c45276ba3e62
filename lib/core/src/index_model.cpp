#include "kfgi/index_model.h"

#include <algorithm>
#include <cstdio>

#include "kfgi/names.h"

namespace kfgi {

namespace {

const std::array<std::string, 5>& slotWords() {
  static const std::array<std::string, 5> words = {"stmt", "cond", "for_init", "for_cond",
                                                   "for_inc"};
  return words;
}

}  // namespace

const std::string& toString(Slot slot) { return wordOf(slotWords(), slot); }

std::optional<Slot> slotNamed(std::string_view word) { return enumOf<Slot>(slotWords(), word); }

std::string contentHash(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void Index::buildLookup() {
  byId_.clear();
  for (std::size_t i = 0; i < statements.size(); ++i) byId_[statements[i].id] = i;
  functionById_.clear();
  for (std::size_t i = 0; i < functions.size(); ++i) functionById_[functions[i].id] = i;
  fileById_.clear();
  for (std::size_t i = 0; i < files.size(); ++i) fileById_[files[i].id] = i;
  siteById_.clear();
  for (std::size_t i = 0; i < sites.size(); ++i) siteById_[sites[i].id] = i;
}

const Site* Index::findSite(const std::string& id) const {
  auto it = siteById_.find(id);
  return it == siteById_.end() ? nullptr : &sites[it->second];
}

const Statement* Index::findStatement(const std::string& id) const {
  auto it = byId_.find(id);
  return it == byId_.end() ? nullptr : &statements[it->second];
}

const Function* Index::findFunction(int id) const {
  auto it = functionById_.find(id);
  return it == functionById_.end() ? nullptr : &functions[it->second];
}

const SourceFile* Index::findFile(int id) const {
  auto it = fileById_.find(id);
  return it == fileById_.end() ? nullptr : &files[it->second];
}

const SourceFile* Index::findFile(const std::string& path) const {
  for (const auto& f : files) {
    if (f.path == path) return &f;
  }
  return nullptr;
}

}  // namespace kfgi
