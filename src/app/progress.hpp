#pragma once
// Progress of a long command on stderr, with the time left. On a terminal: one bar, redrawn in
// place. Otherwise (piped, logged, under a scheduler): a line per step, at most one a second
// and always the first and the last, so that a log shows the run is alive and when it ends.
#include <cstdio>
#include <functional>
#include <string>

namespace liraco::app {

class Progress {
 public:
  // A terminal when stderr is one.
  Progress(std::string label, std::size_t total);
  Progress(std::string label, std::size_t total, bool terminal, std::FILE* out);
  void set_total(std::size_t total) { total_ = total; }
  void update(std::size_t done);
  // update(done) after set_total(total), as the library's progress callbacks call it; the
  // callback refers to this object, which must outlive it.
  std::function<void(std::size_t done, std::size_t total)> callback();
  // Ends the bar's line; the next update starts a new run (its own clock).
  void finish();

  // "12/20 (60%) [#########------] 1m03s elapsed, 42s left" without the bar when `bar_width` is 0.
  static std::string describe(const std::string& label, std::size_t done, std::size_t total, double elapsed_s,
                              int bar_width);
  static std::string duration(double seconds);  // "0.4s", "42s", "1m03s", "2h05m"

 private:
  std::string label_;
  std::size_t total_;
  bool terminal_;
  std::FILE* out_;
  double start_s_;
  double last_print_s_ = -1.0;
  bool drawn_ = false;
};

}  // namespace liraco::app
