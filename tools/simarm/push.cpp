#include "tools/simarm/push.hpp"

#include "tools/simarm/option_fields.hpp"

namespace cosmik::simarm {

Push parsePush(const std::string& text) {
  const FieldReader r("--push", text, "BODY:FX,FY,FZ:AT_S:DURATION_S, e.g. panda_link5:0,40,0:1.0:0.6", 4);
  Push p;
  p.body = r.field(0);
  if (p.body.empty()) r.fail("BODY is empty (a link name, e.g. panda_link5)");
  const std::vector<std::string> f = FieldReader::split(r.field(1), ',');
  if (f.size() != 3) r.fail("FX,FY,FZ '" + r.field(1) + "' needs three numbers [N]");
  p.f_world_N = {r.number(f[0], "FX"), r.number(f[1], "FY"), r.number(f[2], "FZ")};
  if (p.f_world_N.isZero(0.0)) r.fail("FX,FY,FZ must not all be 0 (no push)");
  p.at_s = r.seconds(2, "AT_S");
  p.duration_s = r.number(3, "DURATION_S");
  if (!(p.duration_s > 0.0)) r.fail("DURATION_S must be > 0");
  return p;
}

}  // namespace cosmik::simarm
