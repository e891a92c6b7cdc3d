// The C++ wrapper refuses malformed calls at the ABI boundary with a status
// and a message instead of reading out of bounds.
#include <gtest/gtest.h>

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
