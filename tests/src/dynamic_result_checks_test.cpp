// Exit code 3's test for the dynamic commands: which dynamic results the CLI refuses to report.
#include <gtest/gtest.h>

#include <limits>

#include "src/analysis/checks.hpp"

namespace gearopt {
namespace {

DynamicResult soundResult() {
  DynamicResult r;
  r.rpm = 6000.0;
  r.meshFrequency = 2800.0;
  r.positions = 2;
  r.pairs = 1;
  r.dynamicLoad = {100.0, 110.0};
  r.staticLoad = {100.0, 100.0};
  r.dte = {1e-6, 2e-6};
  r.maxDynamicLoad = 110.0;
  r.maxStaticLoad = 100.0;
  r.dynamicFactor = 1.1;
  r.converged = true;
  r.periodsToSteadyState = 19;
  return r;
}

TEST(DynamicResultProblem, SoundResultPasses) { EXPECT_FALSE(analysis::dynamicResultProblem(soundResult()).has_value()); }

// A speed with no orbit delivers its window statistics: reported, flagged; --strict uses the text.
TEST(DynamicResultProblem, NoOrbitIsReportedNotRefused) {
  DynamicResult r = soundResult();
  r.converged = r.settled = false;
  r.response = ResponseType::Unsettled;
  r.orbitPeriods = 0;
  r.periodsToSteadyState = 1432;
  r.periodPeakSpread = 0.12;
  r.periodicityResidual = 1.93e-1;
  EXPECT_FALSE(analysis::dynamicResultProblem(r).has_value());
  EXPECT_EQ(analysis::unsettledText(r),
            "no orbit of up to 8 mesh periods after 1432 periods (unsettled: per-period peaks spread 12 %)");
}

TEST(DynamicResultProblem, ANonFiniteIntegrationIsRefused) {
  DynamicResult r = soundResult();
  r.finite = false;
  EXPECT_EQ(analysis::dynamicResultProblem(r).value_or(""), "the integration did not stay finite");
}

// Idamp 0 has no steady state by design: it is reported, whatever its end-of-period mismatch.
TEST(DynamicResultProblem, UndampedIsReported) {
  DynamicResult r = soundResult();
  r.undamped = true;
  r.converged = false;
  r.periodicityResidual = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(analysis::dynamicResultProblem(r).has_value());
}

TEST(DynamicResultProblem, NaNInAnArrayIsNamedWithItsIndex) {
  DynamicResult r = soundResult();
  r.dte[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(analysis::dynamicResultProblem(r).value_or(""), "dynamic transmission error[1] is not finite (nan)");
}

TEST(DynamicResultProblem, InfiniteDynamicFactor) {
  DynamicResult r = soundResult();
  r.dynamicFactor = std::numeric_limits<double>::infinity();
  EXPECT_EQ(analysis::dynamicResultProblem(r).value_or(""), "dynamic factor is not finite (inf)");
}

}  // namespace
}  // namespace gearopt
