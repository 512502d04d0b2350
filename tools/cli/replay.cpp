#include "replay.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gaitlab/common/format.hpp"
#include "gaitlab/common/install_location.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/triangle_mesh.hpp"
#include "plots.hpp"

namespace gaitlab::cli {
namespace fs = std::filesystem;
namespace {

// The most terrain cells drawn along either side: larger grids are decimated for display.
constexpr int kMaxTerrainSide = 256;
// The most triangles of visual meshes a page holds (about 2.4 MB of base64 at the most);
// meshes past it are left out, and the page says which.
constexpr std::size_t kMaxMeshTriangles = 100000;
// The most records a page plays (5 min at 50 Hz, about 7 MB): a longer or faster record is
// shown at every Nth row, and the page says so.
constexpr double kMaxFrames = 15000;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0}, "", "cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A CSV line's cells, with RFC 4180 quoting (events.csv's detail column is quoted).
std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  return cells;
}

// timeseries.csv, streamed: only the `wanted` columns of every `every`-th row (and the last),
// so a long run at a high record rate neither fills memory nor the page. Every row is checked
// for its number of cells; the cells kept, for being finite numbers. `killed`: the rows a
// killed run left (timeseries.partial.csv), whose last line may have been cut short: a line
// the file ends in without its newline is left out.
class TimeSeriesFile {
 public:
  TimeSeriesFile(const fs::path& path, const std::set<std::string>& wanted, std::size_t every,
                 bool killed = false)
      : path_(path.string()) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError({path_, 0, 0}, "", "cannot be read");
    std::string line;
    if (!std::getline(in, line)) throw InputError({path_, 1, 1}, "", "is empty: no header");
    const std::vector<std::string> header = csv_cells(line);
    std::vector<int> slot(header.size(), -1);  // per file column, its kept column or -1
    for (std::size_t c = 0; c < header.size(); ++c) {
      const std::string name = header[c].substr(0, header[c].find('['));
      if (wanted.count(name) == 0) continue;
      slot[c] = static_cast<int>(names_.size());
      names_.push_back(name);
    }
    columns_.resize(names_.size());
    int row = 1;
    std::size_t data_rows = 0;
    std::vector<double> last(names_.size());
    bool last_kept = false;
    while (std::getline(in, line)) {
      ++row;
      if (line.empty()) continue;
      if (killed && in.eof()) break;  // cut by the kill
      const bool keep = data_rows++ % every == 0;
      std::size_t c = 0, start = 0;
      for (;; ++c) {
        const std::size_t end = std::min(line.find(',', start), line.size());
        if (c >= header.size()) {
          throw InputError({path_, row, static_cast<int>(start) + 1}, "",
                           "more cells than the header has columns");
        }
        if (slot[c] >= 0) {
          double v = 0;
          const auto [ptr, ec] = std::from_chars(line.data() + start, line.data() + end, v);
          if (ec != std::errc() || ptr != line.data() + end || !std::isfinite(v))
            throw InputError({path_, row, static_cast<int>(start) + 1}, "", "not a finite number");
          last[static_cast<std::size_t>(slot[c])] = v;
        }
        if (end == line.size()) break;
        start = end + 1;
      }
      if (c + 1 != header.size())
        throw InputError({path_, row, 1}, "", "fewer cells than the header has columns");
      if (keep) append_row(last);
      last_kept = keep;
    }
    if (data_rows == 0) throw InputError({path_, 2, 1}, "", "has no rows");
    if (!last_kept) append_row(last);  // the run's end is always shown
  }
  std::size_t rows() const { return columns_.empty() ? 0 : columns_[0].size(); }
  const std::vector<double>* find(const std::string& name) const {
    const auto it = std::find(names_.begin(), names_.end(), name);
    return it == names_.end() ? nullptr : &columns_[static_cast<std::size_t>(it - names_.begin())];
  }
  const std::vector<double>& at(const std::string& name) const {
    if (const auto* c = find(name)) return *c;
    throw InputError({path_, 1, 1}, "", "has no column '" + name + "'");
  }

 private:
  void append_row(const std::vector<double>& values) {
    for (std::size_t c = 0; c < values.size(); ++c) columns_[c].push_back(values[c]);
  }
  std::string path_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

// The lines of a CSV file after its header, counted in chunks (a long run's file is GBs).
std::size_t data_lines(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, 0}, "", "cannot be read");
  std::vector<char> chunk(1 << 20);
  std::size_t lines = 0;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    lines += static_cast<std::size_t>(std::count(chunk.data(), chunk.data() + in.gcount(), '\n'));
  }
  return lines > 0 ? lines - 1 : 0;
}

// The columns the page reads.
std::set<std::string> page_columns(const RobotModel& robot) {
  std::set<std::string> out{"time", "body_x", "body_y", "body_z", "roll",     "pitch",
                            "yaw",  "cog_x",  "cog_y",  "cog_z",  "cog_speed"};
  for (std::size_t j = 0; j < robot.joint_count(); ++j) {
    out.insert(robot.joint(j).name + "_q");
    out.insert(robot.joint(j).name + "_q_desired");
  }
  for (const LegModel& leg : robot.legs()) {
    for (const char* suffix : {"_swing", "_slipping", "_contact", "_normal_force", "_friction_x",
                               "_friction_y", "_friction_z"})
      out.insert(leg.name + suffix);
  }
  return out;
}

std::string base64(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b = static_cast<std::uint32_t>(bytes[i]) << 16 |
                            (i + 1 < size ? static_cast<std::uint32_t>(bytes[i + 1]) << 8 : 0U) |
                            (i + 2 < size ? static_cast<std::uint32_t>(bytes[i + 2]) : 0U);
    out += kAlphabet[b >> 18 & 63];
    out += kAlphabet[b >> 12 & 63];
    out += i + 1 < size ? kAlphabet[b >> 6 & 63] : '=';
    out += i + 2 < size ? kAlphabet[b & 63] : '=';
  }
  return out;
}

// Little-endian float32 or uint8 arrays, as the page decodes them (x86 and ARM are little-endian).
std::string floats(const std::vector<float>& v) {
  return base64(v.data(), v.size() * sizeof(float));
}
std::string bytes(const std::vector<std::uint8_t>& v) {
  return base64(v.data(), v.size());
}

// A JSON string literal, safe inside a <script> element.
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '<': out += "\\u003c"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// Appends the pieces in order. The JSON is built by appending: GCC 12 misreads
// "literal" + std::string chains as overlapping copies (-Werror=restrict).
template <class... Pieces>
void append(std::string& out, const Pieces&... pieces) {
  (out.append(pieces), ...);
}

std::string json_number(double v) {
  return std::isfinite(v) ? format_number(v) : "0";
}

std::string json_vector(const Eigen::Vector3d& v) {
  std::string out = "[";
  for (int i = 0; i < 3; ++i) {
    if (i > 0) out += ',';
    out += json_number(v[i]);
  }
  return out + "]";
}

std::string json_matrix(const Eigen::Matrix3d& m) {  // row-major
  std::string out = "[";
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (r + c > 0) out += ',';
      out += json_number(m(r, c));
    }
  }
  return out + "]";
}

// The robot's visual meshes, each file once, within kMaxMeshTriangles in all.
struct MeshTable {
  std::vector<std::string> files;
  std::string json = "[";
  std::size_t triangles = 0;
  std::vector<std::string> notes;  // meshes left out, and why

  // The mesh's index in the page's list, or -1 when it is left out.
  int index(const std::string& file) {
    if (const auto it = std::find(files.begin(), files.end(), file); it != files.end())
      return static_cast<int>(it - files.begin());
    auto mesh = read_triangle_mesh(file, kMaxMeshTriangles - triangles);
    if (const auto* why = std::get_if<std::string>(&mesh)) {
      notes.push_back("mesh " + file + " not drawn: " + *why);
      files.push_back(file);
      append(json, files.size() > 1 ? "," : "", "null");
      return -1;
    }
    const TriangleMesh& m = std::get<TriangleMesh>(mesh);
    triangles += m.indices.size() / 3;
    files.push_back(file);
    append(json, files.size() > 1 ? "," : "", "{\"positions\":\"", floats(m.positions),
           "\",\"indices\":\"", base64(m.indices.data(), m.indices.size() * 4), "\"}");
    return static_cast<int>(files.size()) - 1;
  }
};

std::string visuals_json(const std::vector<Visual>& visuals, MeshTable& meshes) {
  std::string out = "[";
  bool first = true;
  for (const Visual& v : visuals) {
    const char* kind = v.kind == Visual::Kind::Box        ? "box"
                       : v.kind == Visual::Kind::Sphere   ? "sphere"
                       : v.kind == Visual::Kind::Cylinder ? "cylinder"
                                                          : "mesh";
    const int mesh = v.kind == Visual::Kind::Mesh ? meshes.index(v.mesh) : -1;
    if (v.kind == Visual::Kind::Mesh && mesh < 0) continue;
    append(out, first ? "" : ",", "{\"kind\":\"", kind, "\",\"position\":", json_vector(v.position),
           ",\"rotation\":", json_matrix(v.rotation), ",\"size\":", json_vector(v.size),
           ",\"mesh\":", std::to_string(mesh), "}");
    first = false;
  }
  return out + "]";
}

// The robot's kinematic tree, collision shapes and visuals, for the page's own forward
// kinematics.
std::string robot_json(const RobotModel& robot, MeshTable& meshes) {
  std::string out;
  append(out, "{\"name\":", json_string(robot.name()), ",\"body\":[");
  const BodyModel& body = robot.body();
  for (std::size_t i = 0; i < body.shapes.size(); ++i) {
    const BodyShape& s = body.shapes[i];
    const char* kind = s.kind == BodyShape::Kind::Box      ? "box"
                       : s.kind == BodyShape::Kind::Sphere ? "sphere"
                                                           : "cylinder";
    append(out, i ? "," : "", "{\"kind\":\"", kind, "\",\"position\":", json_vector(s.position),
           ",\"rotation\":", json_matrix(s.rotation), ",\"size\":", json_vector(s.size), "}");
  }
  append(out, "],\"body_visuals\":", visuals_json(body.visuals, meshes), ",\"legs\":[");
  for (std::size_t l = 0; l < robot.leg_count(); ++l) {
    const LegModel& leg = robot.leg(l);
    append(out, l ? "," : "", "{\"name\":", json_string(leg.name),
           ",\"mount\":", json_vector(leg.mount),
           ",\"mount_rotation\":", json_matrix(leg.mount_rotation),
           ",\"foot\":", json_vector(leg.foot), ",\"foot_radius\":", json_number(leg.foot_radius),
           ",\"joints\":[");
    for (std::size_t j = 0; j < leg.joints.size(); ++j) {
      const JointModel& joint = leg.joints[j];
      append(out, j ? "," : "", "{\"name\":", json_string(joint.name),
             ",\"origin\":", json_vector(joint.origin),
             ",\"origin_rotation\":", json_matrix(joint.origin_rotation),
             ",\"axis\":", json_vector(joint.axis),
             ",\"visuals\":", visuals_json(joint.visuals, meshes), "}");
    }
    out += "]}";
  }
  out += "]}";
  return out;
}

std::string terrain_json(const Heightfield& terrain, int& decimation) {
  decimation = std::max(
      1, static_cast<int>(std::ceil(static_cast<double>(std::max(terrain.nx(), terrain.ny())) /
                                    kMaxTerrainSide)));
  const int nx = (terrain.nx() - 1) / decimation + 1, ny = (terrain.ny() - 1) / decimation + 1;
  std::vector<float> heights;
  std::vector<std::uint8_t> measured;
  bool any_filled = false;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      heights.push_back(static_cast<float>(terrain.at(ix * decimation, iy * decimation)));
      const bool m = terrain.measured_at(ix * decimation, iy * decimation);
      any_filled = any_filled || !m;
      measured.push_back(m ? 1 : 0);
    }
  }
  std::string out;
  append(out, "{\"nx\":", std::to_string(nx), ",\"ny\":", std::to_string(ny),
         ",\"resolution\":", json_number(terrain.resolution() * decimation), ",\"origin\":[",
         json_number(terrain.origin().x()), ",", json_number(terrain.origin().y()),
         "],\"decimation\":", std::to_string(decimation), ",\"cells\":[",
         std::to_string(terrain.nx()), ",", std::to_string(terrain.ny()), "],\"heights\":\"",
         floats(heights), "\",\"measured\":");
  if (any_filled) {
    append(out, "\"", bytes(measured), "\"}");
  } else {
    out += "null}";
  }
  return out;
}

struct RunPage {
  std::string json;
  std::size_t frames = 0;
  std::size_t every = 1;  // every Nth record shown
  int decimation = 1;
};

RunPage run_json(const fs::path& folder) {
  if (!fs::is_directory(folder))
    throw InputError({folder.string(), 0, 0}, "", "is not a run folder");
  const fs::path config_file = folder / "config.resolved.yaml";
  if (!fs::exists(config_file))
    throw InputError({config_file.string(), 0, 0}, "", "missing: not a run folder");
  const PipelineConfig config =
      load_pipeline_config(config_file.string(), {}, default_plugin_folders());
  const RobotModel& robot = *config.robot_model;
  const Heightfield terrain = run_terrain(config);
  // A killed run's rows are in timeseries.partial.csv (the run never renamed it).
  fs::path series = folder / "timeseries.csv";
  const fs::path partial = partial_csv_path(series.string());
  const bool killed = !fs::exists(series) && fs::exists(partial);
  if (killed) series = partial;
  const std::size_t rows = data_lines(series);
  const auto every =
      static_cast<std::size_t>(std::max(1.0, std::ceil(static_cast<double>(rows) / kMaxFrames)));
  const TimeSeriesFile ts(series, page_columns(robot), every, killed);
  const std::size_t n = ts.rows(), legs = robot.leg_count();

  // Per frame: the base pose, every joint angle, and per foot its centre (this model's forward
  // kinematics, for the test that the page's own agree), contact, forces and flags.
  const bool sensed = ts.find("roll") != nullptr;
  std::vector<float> time(n), base(n * 7), q(n * robot.joint_count()), feet(n * legs * 3);
  std::vector<float> normal(n * legs * 3), friction(n * legs * 3), cog(n * 3), readout(n * 3);
  std::vector<std::uint8_t> contact(n * legs), slipping(n * legs), swing(n * legs);
  const auto* speed = ts.find("cog_speed");
  std::vector<const std::vector<double>*> joint_columns;
  for (std::size_t j = 0; j < robot.joint_count(); ++j)
    joint_columns.push_back(&ts.at(robot.joint(j).name + (sensed ? "_q" : "_q_desired")));
  const auto& t = ts.at("time");
  const auto &bx = ts.at("body_x"), &by = ts.at("body_y"), &bz = ts.at("body_z");
  const auto* roll_column = ts.find("roll");
  const auto* pitch_column = ts.find("pitch");
  const auto* yaw_column = ts.find("yaw");
  const auto* cog_x = ts.find("cog_x");
  const auto* cog_y = ts.find("cog_y");
  const auto* cog_z = ts.find("cog_z");
  // Each foot's columns, found once (a missing one: nullptr; a sensed run has the core's).
  struct FootColumns {
    const std::vector<double>* swing;
    const std::vector<double>* slipping;  // analyser.slip's, when it ran
    const std::vector<double>* contact;
    const std::vector<double>* normal;
    std::array<const std::vector<double>*, 3> friction;
  };
  std::vector<FootColumns> foot_columns;
  for (const LegModel& leg : robot.legs()) {
    FootColumns c{
        &ts.at(leg.name + "_swing"), ts.find(leg.name + "_slipping"), nullptr, nullptr, {}};
    if (sensed) {
      c.contact = &ts.at(leg.name + "_contact");
      c.normal = &ts.at(leg.name + "_normal_force");
      for (std::size_t i = 0; i < 3; ++i) {
        c.friction[i] = ts.find(leg.name + "_friction_" + std::string(1, "xyz"[i]));
      }
    }
    foot_columns.push_back(c);
  }
  for (std::size_t k = 0; k < n; ++k) {
    time[k] = static_cast<float>(t[k]);
    const Eigen::Vector3d p(bx[k], by[k], bz[k]);
    const double roll = sensed ? (*roll_column)[k] : 0, pitch = sensed ? (*pitch_column)[k] : 0;
    const Eigen::Matrix3d r = rpy_to_matrix(roll, pitch, sensed ? (*yaw_column)[k] : 0);
    const Eigen::Quaterniond o(r);
    const double pose[7] = {p.x(), p.y(), p.z(), o.x(), o.y(), o.z(), o.w()};
    for (int i = 0; i < 7; ++i)
      base[k * 7 + static_cast<std::size_t>(i)] = static_cast<float>(pose[i]);
    Eigen::VectorXd angles(static_cast<Eigen::Index>(robot.joint_count()));
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      angles[static_cast<Eigen::Index>(j)] = (*joint_columns[j])[k];
      q[k * robot.joint_count() + j] = static_cast<float>((*joint_columns[j])[k]);
    }
    for (std::size_t l = 0; l < legs; ++l) {
      const LegModel& leg = robot.leg(l);
      const Eigen::Vector3d foot =
          p + r * leg_to_body(leg, leg_forward_kinematics(
                                       leg, angles.segment(leg.first_joint, leg.joint_count())));
      const std::size_t f = k * legs + l;
      for (int i = 0; i < 3; ++i)
        feet[f * 3 + static_cast<std::size_t>(i)] = static_cast<float>(foot[i]);
      const FootColumns& columns = foot_columns[l];
      swing[f] = (*columns.swing)[k] > 0.5 ? 1 : 0;
      if (columns.slipping != nullptr) slipping[f] = (*columns.slipping)[k] > 0.5 ? 1 : 0;
      if (!sensed) continue;
      contact[f] = (*columns.contact)[k] > 0.5 ? 1 : 0;
      // The normal force along the ground's normal under the foot; the friction force as
      // recorded (world frame; a run recorded before it was a vector has no friction arrows).
      const Eigen::Vector3d nf = (*columns.normal)[k] * terrain.normal(foot.x(), foot.y());
      for (std::size_t i = 0; i < 3; ++i) {
        normal[f * 3 + i] = static_cast<float>(nf[static_cast<Eigen::Index>(i)]);
        const auto* column = columns.friction[i];
        friction[f * 3 + i] = column != nullptr ? static_cast<float>((*column)[k]) : 0.0F;
      }
    }
    const Eigen::Vector3d c = cog_x != nullptr
                                  ? Eigen::Vector3d((*cog_x)[k], (*cog_y)[k], (*cog_z)[k])
                                  : robot_centre_of_mass(robot, p, r, angles);
    for (int i = 0; i < 3; ++i) cog[k * 3 + static_cast<std::size_t>(i)] = static_cast<float>(c[i]);
    readout[k * 3] = static_cast<float>(speed ? (*speed)[k] : 0.0);
    readout[k * 3 + 1] = static_cast<float>(roll);
    readout[k * 3 + 2] = static_cast<float>(pitch);
  }

  // Events: slips, unreachable targets, falls, ... as recorded.
  std::string events = "[";
  // A killed run wrote no events.csv: it writes it at the end.
  if (!killed || fs::exists(folder / "events.csv")) {
    std::istringstream in(read_text(folder / "events.csv"));
    std::string line;
    std::getline(in, line);  // header
    bool first = true;
    while (std::getline(in, line)) {
      const std::vector<std::string> c = csv_cells(line);
      if (c.size() < 4) continue;
      double when = 0;
      std::from_chars(c[0].data(), c[0].data() + c[0].size(), when);
      append(events, first ? "" : ",", "{\"time\":", json_number(when),
             ",\"type\":", json_string(c[1]), ",\"subject\":", json_string(c[2]),
             ",\"detail\":", json_string(c[3]), "}");
      first = false;
    }
  }
  events += "]";

  std::string waypoints = "[";
  for (std::size_t i = 0; i < config.task.waypoints.size(); ++i) {
    const Eigen::Vector2d& w = config.task.waypoints[i];
    append(waypoints, i ? "," : "", "[", json_number(w.x()), ",", json_number(w.y()), ",",
           json_number(terrain.height(w.x(), w.y())), "]");
  }
  waypoints += "]";

  const auto type_of = [](const std::optional<StageConfig>& stage, const char* none) {
    return stage ? stage->type : std::string(none);
  };
  RunPage page;
  page.frames = n;
  page.every = every;
  const std::string title =
      type_of(config.gait, "no gait") + ", " + type_of(config.physics, "kinematic") + ", " +
      type_of(config.terrain, "flat ground") + ", seed " + std::to_string(config.task.seed) +
      (killed ? " (killed: the rows it recorded)" : "");
  MeshTable meshes;
  const std::string robot_text = robot_json(robot, meshes);
  std::string notes = "[";
  for (std::size_t i = 0; i < meshes.notes.size(); ++i)
    append(notes, i ? "," : "", json_string(meshes.notes[i]));
  append(page.json, "{\"folder\":", json_string(fs::absolute(folder).lexically_normal().string()),
         ",\"title\":", json_string(title), ",\"sensed\":", sensed ? "true" : "false",
         ",\"robot\":", robot_text, ",\"meshes\":", meshes.json, "],\"notes\":", notes,
         "],\"terrain\":", terrain_json(terrain, page.decimation), ",\"waypoints\":", waypoints,
         ",\"events\":", events, ",\"frames\":", std::to_string(n),
         ",\"every\":", std::to_string(every));
  const std::pair<const char*, std::string> arrays[] = {
      {"time", floats(time)},      {"base", floats(base)},        {"q", floats(q)},
      {"feet", floats(feet)},      {"normal", floats(normal)},    {"friction", floats(friction)},
      {"contact", bytes(contact)}, {"slipping", bytes(slipping)}, {"swing", bytes(swing)},
      {"cog", floats(cog)},        {"readout", floats(readout)}};
  for (const auto& [name, value] : arrays) append(page.json, ",\"", name, "\":\"", value, "\"");
  page.json += "}";
  return page;
}

}  // namespace

std::optional<std::string> replay_player(std::string& why) {
  std::error_code ec;
  const fs::path installed = installed_data_folder() / "replay" / "player.bundle.js";
  for (const fs::path& p : {installed, fs::path(GAITLAB_BUILD_REPLAY_BUNDLE)}) {
    if (fs::is_regular_file(p, ec)) return read_text(p);
  }
  why = "the replay player is not built (" + std::string(GAITLAB_BUILD_REPLAY_BUNDLE) +
        ": tools/setup installs its npm packages, then the build bundles it)";
  return std::nullopt;
}

ReplayStats write_replay(const std::vector<std::string>& runs, const std::string& out) {
  std::string why;
  const auto player = replay_player(why);
  if (!player) throw std::runtime_error(why);
  ReplayStats stats;
  std::string data = "{\"version\":1,\"runs\":[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunPage page = run_json(runs[i]);
    if (i == 0) {
      stats.frames = page.frames;
      stats.every = page.every;
      stats.terrain_decimation = page.decimation;
    }
    append(data, i ? "," : "", page.json);
  }
  data += "]}";
  // A script element ends at the first "</script": the player must not hold one.
  if (player->find("</script") != std::string::npos)
    throw std::runtime_error("the replay player holds '</script' and cannot be inlined");
  std::string page;
  append(page,
         "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<title>gaitlab replay</title>\n</head>\n<body>\n"
         "<script id=\"gaitlab-data\" type=\"application/json\">",
         data, "</script>\n<script>\n", *player, "\n</script>\n</body>\n</html>\n");
  write_file_atomically(out, page);
  stats.bytes = page.size();
  return stats;
}

}  // namespace gaitlab::cli
