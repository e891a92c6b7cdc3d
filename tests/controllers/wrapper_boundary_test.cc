// The C++ wrapper refuses malformed calls at the ABI boundary with a status
// and a message instead of reading out of bounds.
#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "controllers/ssa/ssa.hpp"
#include "support/control_input_storage.hpp"

namespace bis::testing {
namespace {

const bis_controller_plugin* ssa() {
  return reinterpret_cast<const bis_controller_plugin*>(
      bis::controller_plugin<bis::controllers::Ssa>());
}

struct Call {
  bis_status status;
  std::string message;
};

Call call(const bis_control_input& in, uint32_t out_size) {
  void* self = nullptr;
  char text[256] = {0};
  bis_message msg{text, sizeof(text)};
  EXPECT_EQ(ssa()->info.create(nullptr, 0, &self, &msg), BIS_STATUS_OK);
  double u[16] = {0}, lg[16] = {0};
  bis_control_output out{};
  out.struct_size = out_size;
  out.u = u;
  out.lg_phi = lg;
  const bis_status s = ssa()->compute_control(self, &in, &out, &msg);
  ssa()->info.destroy(self);
  return {s, text};
}

TEST(controllers_wrapper, RejectsShortStructs) {
  ControlInputStorage s(4, 2);
  s.add_pair(Vec3(0, 0, 0), Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero(),
             Vec3::Zero(), Eigen::MatrixXd::Identity(6, 4));
  bis_control_input in = s.input();
  EXPECT_EQ(call(in, sizeof(bis_control_output)).status, BIS_STATUS_OK);
  in.struct_size = 8;
  const Call c = call(in, sizeof(bis_control_output));
  EXPECT_EQ(c.status, BIS_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(c.message, "input or output too small");
  EXPECT_EQ(call(s.input(), 8).status, BIS_STATUS_INVALID_ARGUMENT);
}

// A controller that reports what it sees of the control metric (ABI 1.1):
// phi = 1 when has_metric(), and lg_phi = the metric's diagonal.
class MetricProbe {
 public:
  static constexpr const char* kName = "metric_probe";
  static constexpr const char* kVersion = "0.0.1";
  static constexpr const char* kSummary = "Reports the input's metric.";
  static constexpr bis_param_decl kParams[] = {
      real_param("unused", 0.0, 0.0, 1.0, "No effect."),
  };
  explicit MetricProbe(const Params&) {}
  void compute_control(const ControlInput& in, ControlOutput& out) {
    out.set_phi(in.has_metric() ? 1.0 : 0.0);
    if (in.has_metric()) out.lg_phi = in.metric().diagonal();
  }
};

struct ProbeCall {
  bis_status status;
  double phi;
  Eigen::Vector2d lg_phi;
};

ProbeCall probe(const bis_control_input& in) {
  const auto* table = reinterpret_cast<const bis_controller_plugin*>(
      bis::controller_plugin<MetricProbe>());
  void* self = nullptr;
  char text[256] = {0};
  bis_message msg{text, sizeof(text)};
  EXPECT_EQ(table->info.create(nullptr, 0, &self, &msg), BIS_STATUS_OK);
  double u[2] = {0, 0}, lg[2] = {-1, -1};
  bis_control_output out{};
  out.struct_size = sizeof(out);
  out.u = u;
  out.lg_phi = lg;
  out.phi = -1;
  const bis_status status = table->compute_control(self, &in, &out, &msg);
  table->info.destroy(self);
  return {status, out.phi, Eigen::Vector2d(lg[0], lg[1])};
}

// A 1.1 controller behind a 1.0 host (an input ending before `metric`) runs
// and sees no metric, whatever lies beyond struct_size; a 1.1 host's metric
// is seen; an input shorter than 1.0's is refused.
TEST(controllers_wrapper, ReadsTheMetricOnlyWhenTheInputHoldsIt) {
  ControlInputStorage s(4, 2);
  s.add_pair(Vec3(0, 0, 0), Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero(),
             Vec3::Zero(), Eigen::MatrixXd::Identity(6, 4));
  const double metric[4] = {2.0, 0.5, 0.5, 3.0};
  bis_control_input in = s.input();
  in.metric = metric;

  in.struct_size = offsetof(bis_control_input, metric);  // a 1.0 host
  ProbeCall c = probe(in);
  EXPECT_EQ(c.status, BIS_STATUS_OK);
  EXPECT_EQ(c.phi, 0.0);
  EXPECT_EQ(c.lg_phi, Eigen::Vector2d(0, 0));

  in.struct_size = sizeof(bis_control_input);
  c = probe(in);
  EXPECT_EQ(c.status, BIS_STATUS_OK);
  EXPECT_EQ(c.phi, 1.0);
  EXPECT_EQ(c.lg_phi, Eigen::Vector2d(2.0, 3.0));

  in.metric = nullptr;  // a 1.1 host, a model without a metric
  c = probe(in);
  EXPECT_EQ(c.status, BIS_STATUS_OK);
  EXPECT_EQ(c.phi, 0.0);

  in.metric = metric;
  in.struct_size = offsetof(bis_control_input, metric) - 1;
  EXPECT_EQ(probe(in).status, BIS_STATUS_INVALID_ARGUMENT);
  in.struct_size = offsetof(bis_control_input, pairs);
  const Call refused = call(in, sizeof(bis_control_output));
  EXPECT_EQ(refused.status, BIS_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(refused.message, "input or output too small");
  // ssa, a 1.1 controller that ignores the metric, runs on a 1.0 input.
  in.struct_size = offsetof(bis_control_input, metric);
  EXPECT_EQ(call(in, sizeof(bis_control_output)).status, BIS_STATUS_OK);
}

TEST(controllers_wrapper, RejectsDimensionsBeyondCapacity) {
  ControlInputStorage s(4, 2);
  s.add_pair(Vec3(0, 0, 0), Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero(),
             Vec3::Zero(), Eigen::MatrixXd::Identity(6, 4));
  bis_control_input in = s.input();
  in.control_dim = bis::kMaxDim + 1;
  const Call c = call(in, sizeof(bis_control_output));
  EXPECT_EQ(c.status, BIS_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(c.message, "state or control dimension outside 1..16");
}

TEST(controllers_wrapper, RejectsAParameterWithoutAName) {
  const bis_param_value bad[] = {{nullptr, 1.0}};
  void* self = nullptr;
  char text[128] = {0};
  bis_message msg{text, sizeof(text)};
  EXPECT_EQ(ssa()->info.create(bad, 1, &self, &msg),
            BIS_STATUS_INVALID_ARGUMENT);
  EXPECT_STREQ(text, "parameter without a name");
  EXPECT_EQ(self, nullptr);
}

}  // namespace
}  // namespace bis::testing
