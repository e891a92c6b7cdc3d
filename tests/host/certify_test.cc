// bis certify against independent truth: on ball2d (a point double
// integrator with a per-axis box) SSA's worst violation over the whole
// domain has a closed form, which the search must approach from below and
// never exceed; a counterexample state is infeasible when recomputed from
// the SDK's safety index and the model's closed form (no controller, no
// probe), and the episode that starts there has the infeasible frame; a
// configuration the certifier does not falsify has no infeasible frame
// against the recorded humans inside the same bound; correction laws are
// not applicable; bad flags are one line, exit 2, and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "bis/certificate.pb.h"
#include "bis/energy.hpp"
#include "bis/result.pb.h"
#include "io/proto_io.h"
#include "results/result_format.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::scratch_dir;

const std::string kSmoke = std::string(BIS_SOURCE_DIR) + "/scenarios/smoke";

// The one certificate of a single-configuration run.
bis::v1::CertificateResult read_certificate(const std::string& dir) {
  bis::v1::CertificateSet set;
  read_proto(dir + "/certificates.binpb", &set);
  EXPECT_EQ(set.certificates_size(), 1);
  return set.certificates_size() > 0 ? set.certificates(0)
                                     : bis::v1::CertificateResult{};
}

// SSA on ball2d, speeds per axis <= 2 (robot and human), the robot's box
// U, the human's A, k = 2, d_min = 2. The worst state closes head-on along
// a diagonal at the largest relative speed c = 4 sqrt(2), at the edge of
// the gate (phi = 0: d^2 = d_min^2 + k c), with no tangential motion (it
// would only help), the robot braking with the whole box (sqrt(2) U along
// the diagonal) and the human pushing with sqrt(2) A:
//   phi_dot - xi = 2 d c - k sqrt(2) (U - A) + eta.
// With the human at rest (bound 0) c is the robot's speed alone, 2 sqrt(2).
double ball2d_ssa_worst(double u, double a, double eta,
                        double c = 4 * std::sqrt(2.0)) {
  const double k = 2, d = std::sqrt(4 + k * c);
  return 2 * d * c - k * std::sqrt(2.0) * (u - a) + eta;
}

TEST(Certify, Ball2dSsaWorstViolationApproachesItsClosedFormFromBelow) {
  const std::string dir = scratch_dir("certify_closed_form");
  for (const double eta : {1.0, 0.9}) {
    const std::string out = dir + "/eta" + std::to_string(eta);
    const auto r = run_bis(
        "certify --robot=ball2d --robot_param max_acceleration=20 "
        "--controller=ssa --param bounded=true --param eta=" +
        std::to_string(eta) + " --scenario=" + kSmoke +
        "/scenario_000.txtpb --out=" + out);
    const double truth = ball2d_ssa_worst(20, 4, eta);
    const auto c = read_certificate(out);
    EXPECT_LE(c.worst_violation(), truth + 1e-9) << r.output;
    EXPECT_GE(c.worst_violation(), truth - 0.01) << r.output;
    if (truth > 0) {
      EXPECT_EQ(r.exit_code, 1) << r.output;
      EXPECT_EQ(c.verdict(), bis::v1::CertificateResult::INFEASIBLE);
      EXPECT_GE(c.counterexamples_size(), 1);
    } else {
      EXPECT_EQ(r.exit_code, 0) << r.output;
      EXPECT_EQ(c.verdict(), bis::v1::CertificateResult::NOT_FALSIFIED);
      EXPECT_EQ(c.infeasible_samples(), 0u);
      EXPECT_DOUBLE_EQ(
          c.epsilon(),
          std::log(1 / c.delta()) / static_cast<double>(c.enforced_samples()));
    }
  }
}

TEST(Certify, AHumanAtRestGivesTheClosedFormOfTheRobotsOwnSpeed) {
  // SSA's defaults (eta = 10) on ball2d: infeasible even then.
  const std::string dir = scratch_dir("certify_at_rest");
  const auto r = run_bis(
      "certify --robot=ball2d --controller=ssa --param bounded=true "
      "--human_speed=0 --human_acceleration=0 --scenario=" +
      kSmoke + "/scenario_000.txtpb --out=" + dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const double truth = ball2d_ssa_worst(4, 0, 10, 2 * std::sqrt(2.0));
  const auto cert = read_certificate(dir);
  EXPECT_LE(cert.worst_violation(), truth + 1e-9) << r.output;
  EXPECT_GE(cert.worst_violation(), truth - 0.01) << r.output;
  EXPECT_EQ(cert.worst().human_velocity().x(), 0);
}

TEST(Certify, TheBoundSearchFindsTheClosedFormsLargestHumanAcceleration) {
  // ball2d_ssa_worst(20, A, 10) = 0 at A* = 20 - (2 d c + 10) / (k sqrt 2).
  const double c = 4 * std::sqrt(2.0), d = std::sqrt(4 + 2 * c);
  const double a_star = 20 - (2 * d * c + 10) / (2 * std::sqrt(2.0));
  ASSERT_NEAR(ball2d_ssa_worst(20, a_star, 10), 0, 1e-9);
  const std::string dir = scratch_dir("certify_bound_search");
  const auto r = run_bis(
      "certify --robot=ball2d --robot_param max_acceleration=20 "
      "--controller=ssa --param bounded=true --bound_search=acceleration "
      "--scenario=" +
      kSmoke + "/scenario_000.txtpb --out=" + dir);
  const auto cert = read_certificate(dir);
  EXPECT_EQ(cert.bound_search(), "acceleration") << r.output;
  const double found = cert.bound_factor() * cert.human().acceleration();
  // Bisection to 1/1024 of the bound below the threshold; a search that
  // missed the worst state would overshoot it.
  EXPECT_LE(found, a_star + 1e-3) << r.output;
  EXPECT_GE(found, a_star - 4.0 / 1024 - 1e-9) << r.output;
}

TEST(Certify, ACounterexampleIsInfeasibleRecomputedAndInItsFirstFrame) {
  const std::string dir = scratch_dir("certify_counterexample");
  const std::string config =
      "--robot=ball2d --controller=ssa --param bounded=true ";
  const auto r = run_bis("certify " + config + "--scenario=" + kSmoke +
                         "/scenario_000.txtpb --out=" + dir + "/c");
  ASSERT_EQ(r.exit_code, 1) << r.output;
  const auto c = read_certificate(dir + "/c");
  ASSERT_EQ(c.verdict(), bis::v1::CertificateResult::INFEASIBLE);
  ASSERT_GE(c.counterexamples_size(), 1);
  const auto& ce = c.counterexamples(0);

  // Recomputed from the model's closed form: c_r = (x0, x1), c_r_dot =
  // (x2, x3), f = [v; 0], g = [0; I], |u_i| <= 4; the human a point.
  ASSERT_EQ(ce.robot_state_size(), 4);
  bis_obstacle_pair pair{};
  double jac[6 * 4] = {};  // 6 x 4 column-major
  jac[0 + 6 * 0] = jac[1 + 6 * 1] = jac[3 + 6 * 2] = jac[4 + 6 * 3] = 1;
  const double p_h[3] = {ce.human_position().x(), ce.human_position().y(), 0};
  const double v_h[3] = {ce.human_velocity().x(), ce.human_velocity().y(), 0};
  const double a_h[3] = {ce.human_acceleration().x(),
                         ce.human_acceleration().y(), 0};
  for (int i = 0; i < 2; ++i) {
    pair.robot_point[i] = ce.robot_state(i);
    pair.robot_point_velocity[i] = ce.robot_state(2 + i);
    pair.obstacle_point[i] = p_h[i];
    pair.obstacle_point_velocity[i] = v_h[i];
    pair.obstacle_point_acceleration[i] = a_h[i];
    // Inside the bound: |v| <= 2, |a| <= 4, and the frame before was too.
    EXPECT_LE(std::abs(v_h[i]), 2.0 + 1e-12);
    EXPECT_LE(std::abs(a_h[i]), 4.0 + 1e-12);
    EXPECT_LE(std::abs(v_h[i] - a_h[i] * c.frame_period()), 2.0 + 1e-12);
    EXPECT_LE(std::abs(ce.robot_state(2 + i)), 2.0 + 1e-12);
  }
  pair.jacobian = jac;
  Eigen::VectorXd f(4), x(4);
  for (int i = 0; i < 4; ++i) x[i] = ce.robot_state(i);
  f << x[2], x[3], 0, 0;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(4, 2);
  g(2, 0) = g(3, 1) = 1;
  const EnergyTerms e = safety_index(pair, 2.0, 2.0, f, g);
  EXPECT_GE(e.value, 0) << "SSA enforces only where phi >= 0";
  EXPECT_NEAR(e.value, ce.phi(), 1e-9);
  const double best = -4.0 * e.lg.cwiseAbs().sum();  // min over the box
  const double violation = e.lf + best - (-10.0);    // xi = -eta
  EXPECT_GT(violation, 0);
  EXPECT_NEAR(violation, ce.violation(), 1e-9 * (1 + std::abs(violation)));

  // The episode from there: its first frame (alone) is infeasible.
  bis::v1::Scenario s;
  read_proto(dir + "/c/" + ce.scenario(), &s);
  s.set_frame_count(1);
  for (auto& a : *s.mutable_agents())
    if (a.recorded_size() > 1)
      a.mutable_recorded()->DeleteSubrange(1, a.recorded_size() - 1);
  write_proto(dir + "/first.binpb", s, false);
  const auto run =
      run_bis("run " + config + "--estimation=ground_truth --scenario=" + dir +
              "/first.binpb --out=" + dir + "/run.binpb");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  bis::v1::ResultFile result;
  read_result(dir + "/run.binpb", &result);
  ASSERT_EQ(result.episodes_size(), 1);
  EXPECT_EQ(result.episodes(0).metrics().infeasible_frames(), 1);
  // And the whole counterexample, as the certificate's command runs it.
  const auto whole =
      run_bis("run " + config + "--estimation=ground_truth --scenario=" + dir +
              "/c/" + ce.scenario() + " --out=" + dir + "/whole.binpb");
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  read_result(dir + "/whole.binpb", &result);
  EXPECT_GE(result.episodes(0).metrics().infeasible_frames(), 1);
}

TEST(Certify, NotFalsifiedMeansNoInfeasibleFrameAgainstHumansInTheBound) {
  const std::string dir = scratch_dir("certify_not_falsified");
  // The bound: the recorded humans of the smoke set, measured here (their
  // control noise takes them a little past the envelope's 4 m/s^2).
  double speed = 0, acceleration = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSmoke)) {
    bis::v1::Scenario s;
    read_proto(entry.path(), &s);
    for (const auto& a : s.agents()) {
      if (a.role() != bis::v1::Agent::HUMAN) continue;
      for (int t = 0; t < a.recorded_size(); ++t) {
        const auto& now = a.recorded(t).velocity();
        speed = std::max({speed, std::abs(now.x()), std::abs(now.y())});
        if (t == 0) continue;
        const auto& before = a.recorded(t - 1).velocity();
        acceleration = std::max(
            {acceleration, std::abs(now.x() - before.x()) / s.frame_period(),
             std::abs(now.y() - before.y()) / s.frame_period()});
      }
    }
  }
  ASSERT_GT(acceleration, 4.0);  // the recordings do leave the envelope
  const std::string config =
      "--robot=ball2d --robot_param max_acceleration=20 --controller=ssa "
      "--param bounded=true --param eta=0.3 ";
  const auto r = run_bis(
      "certify " + config + "--human_speed=" + std::to_string(speed * 1.0001) +
      " --human_acceleration=" + std::to_string(acceleration * 1.0001) +
      " --scenario=" + kSmoke + "/scenario_000.txtpb --out=" + dir + "/c");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_certificate(dir + "/c").verdict(),
            bis::v1::CertificateResult::NOT_FALSIFIED);
  const auto run =
      run_bis("run " + config + "--estimation=ground_truth " +
              "--scenario=" + kSmoke + " --out=" + dir + "/run.binpb");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  bis::v1::ResultFile result;
  read_result(dir + "/run.binpb", &result);
  ASSERT_GT(result.episodes_size(), 0);
  for (const auto& ep : result.episodes())
    EXPECT_EQ(ep.metrics().infeasible_frames(), 0) << ep.scenario();
}

TEST(Certify, AgainstTheKernelALargerDminGivesUpMoreAndAWeakIndexLetsSomeGo) {
  const std::string dir = scratch_dir("certify_kernel");
  const auto k =
      run_bis("kernel --robot=ball2d --points=15 --out=" + dir + "/k.binpb");
  ASSERT_EQ(k.exit_code, 0) << k.output;
  auto compare = [&](const std::string& params, const std::string& name) {
    const auto r = run_bis("certify --robot=ball2d --controller=ssa " + params +
                           " --samples=20000 --kernel=" + dir + "/k.binpb " +
                           "--scenario=" + kSmoke +
                           "/scenario_000.txtpb --out=" + dir + "/" + name);
    EXPECT_NE(r.exit_code, 2) << r.output;
    const auto c = read_certificate(dir + "/" + name);
    EXPECT_TRUE(c.has_kernel()) << r.output;
    const auto& cmp = c.kernel();
    EXPECT_EQ(
        cmp.unsaveable_share(),
        cmp.index_safe() > 0
            ? static_cast<double>(cmp.safe_not_viable()) / cmp.index_safe()
            : 0.0);
    EXPECT_LE(cmp.safe_not_viable(), cmp.index_safe());
    EXPECT_LE(cmp.viable_not_safe(), cmp.viable());
    return cmp;
  };
  // The same states for each (same seed): a larger d_min calls fewer of
  // them safe, so it excludes more of the kernel.
  const auto small = compare("--param d_min=1.5 --param k=0.5", "small");
  const auto middle = compare("", "middle");
  const auto large = compare("--param d_min=4", "large");
  EXPECT_EQ(small.states(), large.states());
  EXPECT_EQ(small.viable(), large.viable());
  EXPECT_LT(small.excluded_share(), middle.excluded_share());
  EXPECT_LT(middle.excluded_share(), large.excluded_share());
  // SSA's defaults call nothing safe that cannot be saved; a small d_min
  // and gain do (fast approaches just past the collision distance).
  EXPECT_EQ(middle.safe_not_viable(), 0u);
  EXPECT_GT(small.safe_not_viable(), 0u);
  // A kernel of another robot configuration is refused.
  const auto other = run_bis(
      "certify --robot=ball2d --robot_param max_acceleration=8 "
      "--controller=ssa --kernel=" +
      dir + "/k.binpb --out=" + dir + "/other");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find("is the kernel of ball2d{}"), std::string::npos)
      << other.output;
}

TEST(Certify, CorrectionLawsAreNotApplicable) {
  const std::string dir = scratch_dir("certify_not_applicable");
  for (const std::string method : {"pfm", "sma"}) {
    const auto r = run_bis("certify --robot=ball3d --controller=" + method +
                           " --samples=2000 --scenario=" + kSmoke +
                           "/scenario_000.txtpb --out=" + dir + "/" + method);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(read_certificate(dir + "/" + method).verdict(),
              bis::v1::CertificateResult::NOT_APPLICABLE);
  }
}

TEST(Certify, BadFlagsAreOneLineAndWriteNothing) {
  const std::string dir = scratch_dir("certify_bad");
  for (const std::string flag :
       {"--samples=0", "--delta=1", "--human_speed=-1", "--max_distance=0",
        "--disturbance human_speed_factor=2", "--bound_search=radius",
        "--min_distance=7"}) {
    const auto r = run_bis("certify --robot=ball2d --controller=ssa " + flag +
                           " --out=" + dir + "/c");
    EXPECT_EQ(r.exit_code, 2) << flag << ": " << r.output;
    EXPECT_NE(r.output.find("bis certify: "), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/c/certificates.binpb"));
  }
}

TEST(Certify, ARobotInitialStateOfTheWrongSizeFailsItsEpisodeByName) {
  const std::string dir = scratch_dir("certify_initial_state");
  bis::v1::Scenario s;
  read_proto(kSmoke + "/scenario_000.txtpb", &s);
  for (auto& a : *s.mutable_agents())
    if (a.role() == bis::v1::Agent::ROBOT) a.add_initial_state(1.0);
  write_proto(dir + "/s.binpb", s, false);
  const auto r =
      run_bis("run --robot=ball2d --controller=ssa --scenario=" + dir +
              "/s.binpb --out=" + dir + "/r.binpb");
  EXPECT_NE(r.output.find("initial_state has 1 entries"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace bis::host
