// Coarse CI version of cases/dambreak-2d (10 elements across the column, no-slip walls,
// tank 5a, structured initial mesh, remeshing every step with the default settings).
// The case's acceptance is the surge front within 10% of both digitized Martin & Moyce
// series for T in [0.8, 3] and the water volume within 2%. This resolution does NOT meet
// it: measured with the remesher of this version (node insertion at long-edge midpoints),
// the front leads the experiment by +9% at T = 0.85, +21% at 1.21, +13% at 2.0 and +10%
// at 2.55, and the water volume grows steadily to +8.2% at T = 2.6 (earlier remesher
// versions: +16% and +2.7..5%; without node management the volume swings -4..+2%).
// So this test guards against a broken scheme (a front off by a factor, a column that does
// not collapse, mass appearing or vanishing by more than 10%) at 25% and 10%, on
// T in [0.8, 2.6] to keep CI short; the acceptance itself is checked by the case.
#include "dambreak_run.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace slidewave::solver::testing {
namespace {

TEST(DamBreak2d, SurgeFrontFollowsMartinMoyce) {
  DamBreakSpec spec;
  spec.cells_per_width = 10;
  spec.end_T = 2.6;
  const auto samples = run_dambreak_2d(spec);
  ASSERT_FALSE(samples.empty());
  double max_volume_change = 0.0;
  for (const auto& s : samples) max_volume_change = std::max(max_volume_change, std::abs(s.volume_change));
  std::printf("max |volume change| %.3g over %zu steps\n", max_volume_change, samples.size());
  EXPECT_LT(max_volume_change, 0.10);
  for (const std::string series : {"a1", "a2"}) {
    const auto data = read_martin_moyce(SLIDEWAVE_DATA_DIR "/experiments/martin_moyce_1952_pysph.csv", series);
    ASSERT_FALSE(data.empty());
    for (const auto& [T, Z] : data) {
      if (T < 0.8 || T > spec.end_T) continue;
      const double Z_sim = front_at(samples, T);
      std::printf("%s T %.3f Z exp %.3f sim %.3f error %+.1f%%\n", series.c_str(), T, Z, Z_sim, 100.0 * (Z_sim - Z) / Z);
      EXPECT_NEAR(Z_sim, Z, 0.25 * Z) << series << " at T = " << T;
    }
  }
}

}  // namespace
}  // namespace slidewave::solver::testing
