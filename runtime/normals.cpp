// A batch of surface normals, out of line: compiled for the library's
// target, whose vectors a program including plotting_rules.h need not share.
#include <cstring>

#include "isocloud/runtime/plotting_rules.h"
#include "lanes.h"

namespace isocloud::runtime::rules {

static_assert(column_lanes % lanes::native == 0);

// Each lane's operations are those of libstdc++'s three-argument std::hypot
// (GCC 12's <cmath>), in its order, and then of the division by the length
// (-ffp-contract=off keeps them apart); the property test holds the two to
// the bit.
void unit_normals(std::size_t n, double* x, double* y, double* z) {
  using lanes::Native;
  for (std::size_t i = 0; i < n; i += lanes::native) {
    const Native gx = lanes::load<Native>(x + i), gy = lanes::load<Native>(y + i), gz = lanes::load<Native>(z + i);
    const Native ax = lanes::magnitude(gx), ay = lanes::magnitude(gy), az = lanes::magnitude(gz);
    const Native largest = lanes::choose(ax < ay, lanes::choose(ay < az, az, ay), lanes::choose(ax < az, az, ax));
    const Native sx = ax / largest, sy = ay / largest, sz = az / largest;
    const Native length = lanes::choose(largest != 0, largest * lanes::sqrt(sx * sx + sy * sy + sz * sz), Native{});
    const auto usable = (length > 0) & lanes::finite(length);
    const Native unit[3] = {lanes::choose(usable, gx / length, Native{}), lanes::choose(usable, gy / length, Native{}),
                            lanes::choose(usable, gz / length, Native{})};
    std::memcpy(x + i, &unit[0], sizeof(Native));
    std::memcpy(y + i, &unit[1], sizeof(Native));
    std::memcpy(z + i, &unit[2], sizeof(Native));
  }
}

}  // namespace isocloud::runtime::rules
