#include "src/io/problem_list.hpp"

#include <algorithm>

#include "models/errors.hpp"

namespace gearopt::io {

void ProblemList::add(Problem problem) {
  const int line = problem.origin.line;
  entries_.push_back({std::move(problem), line});
}

void ProblemList::add(int line, std::string text) {
  Problem p;
  p.origin.file = file_;
  p.origin.line = lines_ ? line : 0;
  p.text = std::move(text);
  entries_.push_back({std::move(p), line});
}

void ProblemList::addOption(std::string option, std::string text) {
  Problem p;
  p.origin.option = std::move(option);
  p.text = std::move(text);
  entries_.push_back({std::move(p), 0});
}

std::vector<std::string> ProblemList::messages() const {
  std::vector<std::string> files;
  for (const Entry& e : entries_) {
    const Origin& o = e.problem.origin;
    if (o.option.empty() && std::find(files.begin(), files.end(), o.file) == files.end()) files.push_back(o.file);
  }
  const auto rank = [&](const Entry& e) {
    const Origin& o = e.problem.origin;
    if (!o.option.empty()) return std::make_pair(files.size(), 0);
    const auto file = static_cast<std::size_t>(std::find(files.begin(), files.end(), o.file) - files.begin());
    return std::make_pair(file, e.line);
  };
  std::vector<const Entry*> sorted;
  for (const Entry& e : entries_) sorted.push_back(&e);
  std::stable_sort(sorted.begin(), sorted.end(), [&](const Entry* a, const Entry* b) { return rank(*a) < rank(*b); });
  std::vector<std::string> messages;
  for (const Entry* e : sorted) messages.push_back(e->problem.message());
  return messages;
}

void ProblemList::raise() const { throw InputError(messages()); }

}  // namespace gearopt::io
