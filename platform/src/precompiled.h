// The host's precompiled header (cmake/BisPrecompiled.cmake): what most of
// the host's, the command's and the host tests' files include. Only
// external and generated headers, so that editing a host header does not
// rebuild every file. Every file still includes what it uses itself.
#ifndef BIS_PRECOMPILED_H_
#define BIS_PRECOMPILED_H_

#include <google/protobuf/message.h>

#include <Eigen/Core>
#include <algorithm>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "bis/experiment.pb.h"
#include "bis/plugin.hpp"
#include "bis/result.pb.h"
#include "bis/scenario.pb.h"

#endif  // BIS_PRECOMPILED_H_
