// Every problem found in one input, reported together as users read them: grouped by file in
// order of first appearance (a model, then its .MOD profile), each file's in line order, the
// command line's options last. The one list of the model readers and validator, the study reader
// and the chart readers.
#pragma once

#include <string>
#include <vector>

#include "src/io/model_tree.hpp"

namespace gearopt::io {

class ProblemList {
 public:
  ProblemList() = default;
  // Problems of `file` added by line; `lines` false for a text a program wrote (a Python dict's
  // YAML), whose line numbers mean nothing to its user: its messages name the file alone, still
  // in line order.
  explicit ProblemList(std::string file, bool lines = true) : file_(std::move(file)), lines_(lines) {}

  void add(Problem problem);
  // `text` ("FIELD = VALUE: what (expected …)") at `line` of this list's file (0: the file).
  void add(int line, std::string text);
  // `text` about a command-line option ("--objective noise").
  void addOption(std::string option, std::string text);

  bool empty() const { return entries_.empty(); }
  // "WHERE: TEXT", ordered.
  std::vector<std::string> messages() const;
  // Throws InputError with messages().
  [[noreturn]] void raise() const;

 private:
  struct Entry {
    Problem problem;
    int line = 0;  // the order within its file (the message may not show it)
  };
  std::string file_;
  bool lines_ = true;
  std::vector<Entry> entries_;
};

}  // namespace gearopt::io
