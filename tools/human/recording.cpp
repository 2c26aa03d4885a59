#include "tools/human/recording.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cosmik/human_capsules_t.hpp"

namespace cosmik::human {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& reason) {
  throw std::invalid_argument(where + ": " + reason);
}

human_input::BodyPart partFromText(const std::string& text, const std::string& where) {
  if (const auto p = human_input::bodyPartFromName(text)) return *p;
  std::size_t used = 0;
  int id = -1;
  try {
    id = std::stoi(text, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used != text.size() || !human_input::isKnownBodyPart(id))
    fail(where, "unknown body part '" + text + "' (a PART_* name such as forearm_right, or its id)");
  return static_cast<human_input::BodyPart>(id);
}

void checkCapsule(const RecordedCapsule& c, const std::string& where) {
  if (!c.p_a_m.allFinite() || !c.p_b_m.allFinite()) fail(where, "endpoints must be finite");
  if (!(c.radius_m > 0.0 && std::isfinite(c.radius_m))) fail(where, "radius_m must be > 0, got " + std::to_string(c.radius_m));
  if (c.person < 0) fail(where, "person must be >= 0");
}

/// The frame at t_s: the last one, or a new one after it; times must not go back.
RecordedFrame& frameAt(Recording& r, double t_s, const std::string& where) {
  if (!std::isfinite(t_s) || t_s < 0.0) fail(where, "t_s must be finite and >= 0");
  if (r.frames.empty() || t_s > r.frames.back().t_s) {
    r.frames.push_back({t_s, {}});
  } else if (t_s < r.frames.back().t_s) {
    fail(where, "t_s goes back in time (" + std::to_string(t_s) + " after " + std::to_string(r.frames.back().t_s) + ")");
  }
  return r.frames.back();
}

void add(RecordedFrame& frame, const RecordedCapsule& c, const std::string& where) {
  if (frame.capsules.size() >= static_cast<std::size_t>(human_capsules_t::MAX_CAPSULES))
    fail(where, "more than " + std::to_string(+human_capsules_t::MAX_CAPSULES) + " capsules at t_s " +
                    std::to_string(frame.t_s));
  frame.capsules.push_back(c);
}

double csvNumber(const std::string& cell, const std::string& where) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(cell, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used == 0 || used != cell.size()) fail(where, "expected a number, got '" + cell + "'");
  return v;
}

Eigen::Vector3d jsonVec3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    fail(where, "expected [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

}  // namespace

Recording parseRecordingCsv(std::istream& in, const std::string& name) {
  static const char* const kColumns[] = {"t_s", "person", "part", "ax", "ay", "az", "bx", "by", "bz", "radius_m"};
  Recording r;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || line.rfind("t_s,", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    const std::string where = name + ":" + std::to_string(line_no);
    if (cells.size() != 10) fail(where, "expected 10 columns t_s,person,part,ax,ay,az,bx,by,bz,radius_m, got " + std::to_string(cells.size()));
    const auto num = [&](int col) { return csvNumber(cells[static_cast<std::size_t>(col)], where + " (" + kColumns[col] + ")"); };
    RecordedCapsule c;
    const double person = num(1);
    if (person != std::floor(person)) fail(where + " (person)", "expected an integer");
    c.person = static_cast<int>(person);
    c.part = partFromText(cells[2], where + " (part)");
    c.p_a_m = {num(3), num(4), num(5)};
    c.p_b_m = {num(6), num(7), num(8)};
    c.radius_m = num(9);
    checkCapsule(c, where);
    add(frameAt(r, num(0), where), c, where);
  }
  if (r.frames.empty()) fail(name, "no capsule rows");
  return r;
}

Recording parseRecordingJson(const std::string& text, const std::string& name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail(name, e.what());
  }
  if (!doc.is_object() || !doc.contains("frames") || !doc["frames"].is_array()) fail(name, "frames: expected a list");
  Recording r;
  for (std::size_t i = 0; i < doc["frames"].size(); ++i) {
    const nlohmann::json& f = doc["frames"][i];
    const std::string fkey = name + ": frames[" + std::to_string(i) + "]";
    if (!f.is_object() || !f.contains("t_s") || !f["t_s"].is_number()) fail(fkey + ".t_s", "expected a number");
    if (!f.contains("capsules") || !f["capsules"].is_array()) fail(fkey + ".capsules", "expected a list");
    RecordedFrame& frame = frameAt(r, f["t_s"].get<double>(), fkey + ".t_s");
    for (std::size_t k = 0; k < f["capsules"].size(); ++k) {
      const nlohmann::json& cj = f["capsules"][k];
      const std::string ckey = fkey + ".capsules[" + std::to_string(k) + "]";
      if (!cj.is_object()) fail(ckey, "expected {person, part, a, b, radius_m}");
      RecordedCapsule c;
      if (cj.contains("person")) {
        if (!cj["person"].is_number_integer()) fail(ckey + ".person", "expected an integer");
        c.person = cj["person"].get<int>();
      }
      if (!cj.contains("part")) fail(ckey + ".part", "missing");
      c.part = partFromText(cj["part"].is_string() ? cj["part"].get<std::string>() : cj["part"].dump(), ckey + ".part");
      if (!cj.contains("a") || !cj.contains("b")) fail(ckey, "a and b are required");
      c.p_a_m = jsonVec3(cj["a"], ckey + ".a");
      c.p_b_m = jsonVec3(cj["b"], ckey + ".b");
      if (!cj.contains("radius_m") || !cj["radius_m"].is_number()) fail(ckey + ".radius_m", "expected a number");
      c.radius_m = cj["radius_m"].get<double>();
      checkCapsule(c, ckey);
      add(frame, c, ckey);
    }
  }
  if (r.frames.empty()) fail(name, "frames: empty");
  return r;
}

Recording loadRecording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open");
  const auto ends = [&](const std::string& ext) {
    return path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends(".csv")) return parseRecordingCsv(in, path);
  if (ends(".json")) {
    std::stringstream ss;
    ss << in.rdbuf();
    return parseRecordingJson(ss.str(), path);
  }
  throw std::invalid_argument(path + ": expected a .csv or .json file");
}

}  // namespace cosmik::human
