// Exit code 3's test: which static results the CLI refuses to report.
#include <gtest/gtest.h>

#include <limits>

#include "src/analysis/checks.hpp"

namespace gearopt {
namespace {

StaticResult soundResult() {
  StaticResult r;
  r.converged = true;
  r.positions = 2;
  r.pairs = 1;
  r.ste = {1e-6, 2e-6};
  r.meshStiffness = {1e8, 1e8};
  r.pairLoad = {100.0, 100.0};
  r.transmittedLoad = 100.0;
  r.stePtp = 1e-6;
  return r;
}

TEST(StaticResultProblem, SoundResultPasses) { EXPECT_FALSE(analysis::staticResultProblem(soundResult()).has_value()); }

TEST(StaticResultProblem, NonConvergence) {
  StaticResult r = soundResult();
  r.converged = false;
  r.maxIterations = 61;
  EXPECT_EQ(analysis::staticResultProblem(r).value_or(""), "the static solution did not converge (61 iterations)");
}

TEST(StaticResultProblem, NaNInAnArrayIsNamedWithItsIndex) {
  StaticResult r = soundResult();
  r.pairLoad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(analysis::staticResultProblem(r).value_or(""), "pair load[1] is not finite (nan)");
}

TEST(StaticResultProblem, InfiniteSummaryValue) {
  StaticResult r = soundResult();
  r.stePtp = std::numeric_limits<double>::infinity();
  EXPECT_EQ(analysis::staticResultProblem(r).value_or(""), "summary value[1] is not finite (inf)");
}

}  // namespace
}  // namespace gearopt
