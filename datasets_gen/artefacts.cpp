#include "datasets_gen/artefacts.h"

#include "core/error.h"
#include "datasets_gen/rng.h"

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace bodyskel {

namespace {

struct Named {
  const char* name;
  bool Artefacts::*flag;
};
constexpr std::array<Named, 7> kNames{{
    {"noise", &Artefacts::noise},
    {"holes", &Artefacts::holes},
    {"specks", &Artefacts::specks},
    {"duplicate_vertices", &Artefacts::duplicate_vertices},
    {"uneven_density", &Artefacts::uneven_density},
    {"shells", &Artefacts::shells},
    {"skirt", &Artefacts::skirt},
}};

}  // namespace

Artefacts Artefacts::all() {
  Artefacts a;
  for (const Named& n : kNames) a.*n.flag = true;
  return a;
}

Artefacts parse_artefacts(std::string_view list) {
  Artefacts a;
  std::string text;
  for (char c : list)
    if (c != ' ' && c != '\t') text += c;
  if (text.empty() || text == "none") return a;
  if (text == "all") return Artefacts::all();
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    if (!item.empty()) {
      auto it = std::find_if(kNames.begin(), kNames.end(), [&](const Named& n) { return item == n.name; });
      if (it == kNames.end()) {
        std::string valid;
        for (const Named& n : kNames) valid += std::string(valid.empty() ? "" : ", ") + n.name;
        throw InputError("artefact list", "unknown artefact '" + item + "'", "use all, none or a comma list of " + valid);
      }
      a.*it->flag = true;
    }
    start = end + 1;
  }
  return a;
}

std::string to_string(const Artefacts& a) {
  std::string out;
  for (const Named& n : kNames)
    if (a.*n.flag) out += std::string(out.empty() ? "" : ",") + n.name;
  return out.empty() ? "none" : out;
}

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::vector<Vec3> vertex_normals(const Mesh& m) {
  std::vector<Vec3> n(m.vertex_count(), Vec3::Zero());
  for (const Tri& t : m.triangles) {
    Vec3 a = (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    for (uint32_t v : t) n[v] += a;
  }
  for (Vec3& v : n) {
    float l = v.norm();
    v = l > 0.0f ? Vec3(v / l) : Vec3::Zero();
  }
  return n;
}

// Drops vertices no triangle uses, keeping the order of the rest.
void drop_unreferenced(Mesh& m, std::vector<uint8_t>& parts) {
  std::vector<uint32_t> remap(m.vertex_count(), UINT32_MAX);
  for (const Tri& t : m.triangles)
    for (uint32_t v : t) remap[v] = 0;
  uint32_t next = 0;
  for (uint32_t v = 0; v < m.vertex_count(); ++v)
    if (remap[v] == 0) {
      remap[v] = next;
      m.positions[next] = m.positions[v];
      parts[next] = parts[v];
      ++next;
    }
  m.positions.resize(next);
  parts.resize(next);
  for (Tri& t : m.triangles)
    for (uint32_t& v : t) v = remap[v];
}

uint32_t nearest_vertex(const Mesh& m, const Vec3& p) {
  uint32_t best = 0;
  float d = std::numeric_limits<float>::infinity();
  for (uint32_t v = 0; v < m.vertex_count(); ++v) {
    float e = (m.positions[v] - p).squaredNorm();
    if (e < d) {
      d = e;
      best = v;
    }
  }
  return best;
}

// ---- uneven density -------------------------------------------------------------------
// Splits every edge marked, and each triangle by its number of marked edges (1:2, 1:3,
// 1:4), keeping the winding. Midpoints stay on the flat triangles: at marching-cubes
// densities they are within cell^2 / (8 * radius of curvature) of the surface (~0.02 mm at
// a million triangles), far below any noise.
size_t refine(Mesh& m, std::vector<uint8_t>& parts, const BodyField& f, const std::vector<bool>& tri_marked) {
  // Marked edges, sorted: the midpoint of marked edge i is vertex first_new + i.
  std::vector<uint64_t> edges;
  std::vector<uint8_t> touched(m.vertex_count(), 0);
  for (size_t t = 0; t < m.triangles.size(); ++t)
    if (tri_marked[t])
      for (int k = 0; k < 3; ++k) {
        edges.push_back(edge_key(m.triangles[t][k], m.triangles[t][(k + 1) % 3]));
        touched[m.triangles[t][k]] = 1;
      }
  tbb::parallel_sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const uint32_t first_new = m.vertex_count();
  m.positions.resize(first_new + edges.size());
  tbb::parallel_for(size_t(0), edges.size(), [&](size_t i) {
    m.positions[first_new + i] = 0.5f * (m.positions[edges[i] >> 32] + m.positions[edges[i] & 0xffffffffu]);
  });
  std::vector<uint8_t> new_parts = f.dominant_parts(std::span<const Vec3>(m.positions).subspan(first_new));
  parts.insert(parts.end(), new_parts.begin(), new_parts.end());
  auto midpoint = [&](uint32_t a, uint32_t b) {
    if (!touched[a] || !touched[b]) return UINT32_MAX;
    auto it = std::lower_bound(edges.begin(), edges.end(), edge_key(a, b));
    return it != edges.end() && *it == edge_key(a, b) ? uint32_t(first_new + (it - edges.begin())) : UINT32_MAX;
  };

  std::vector<Tri> out;
  out.reserve(m.triangles.size() * 2);
  for (const Tri& t : m.triangles) {
    std::array<uint32_t, 3> e;  // midpoint of edge k (t[k], t[k+1]) or UINT32_MAX
    int marked = 0;
    for (int k = 0; k < 3; ++k) {
      e[k] = midpoint(t[k], t[(k + 1) % 3]);
      marked += e[k] != UINT32_MAX;
    }
    if (marked == 0) {
      out.push_back(t);
    } else if (marked == 3) {
      out.push_back({t[0], e[0], e[2]});
      out.push_back({e[0], t[1], e[1]});
      out.push_back({e[2], e[1], t[2]});
      out.push_back({e[0], e[1], e[2]});
    } else {
      // Rotate so that edge 0 is marked and, with two, edge 1 is the other one.
      int r = 0;
      if (marked == 1) {
        while (e[r] == UINT32_MAX) ++r;
      } else {
        while (!(e[r] != UINT32_MAX && e[(r + 1) % 3] != UINT32_MAX)) ++r;
      }
      const uint32_t a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3], mab = e[r], mbc = e[(r + 1) % 3];
      if (marked == 1) {
        out.push_back({a, mab, c});
        out.push_back({mab, b, c});
      } else {
        out.push_back({mab, b, mbc});
        out.push_back({a, mab, mbc});
        out.push_back({a, mbc, c});
      }
    }
  }
  const size_t added = out.size() - m.triangles.size();
  m.triangles.swap(out);
  return added;
}

nlohmann::json add_uneven_density(Rng& r, Mesh& m, std::vector<uint8_t>& parts, const BodyField& f, float H) {
  nlohmann::json rec = nlohmann::json::array();
  size_t added = 0;
  for (int ball = 0; ball < 2; ++ball) {
    const Vec3 centre = m.positions[r.below(m.vertex_count())];
    const float radius = r.uniform(0.04f, 0.1f) * H;
    for (float level_radius : {radius, 0.5f * radius}) {
      std::vector<bool> marked(m.triangles.size());
      for (size_t t = 0; t < m.triangles.size(); ++t) {
        const Tri& tr = m.triangles[t];
        Vec3 c = (m.positions[tr[0]] + m.positions[tr[1]] + m.positions[tr[2]]) / 3.0f;
        marked[t] = (c - centre).norm() < level_radius;
      }
      added += refine(m, parts, f, marked);
    }
    rec.push_back({{"radius", radius / H}});
  }
  return {{"balls", rec}, {"added_triangles", added}};
}

// ---- noise ------------------------------------------------------------------------------
nlohmann::json add_noise(Rng& r, Mesh& m, float H) {
  const float sigma = r.uniform(0.0004f, 0.0012f) * H;
  std::vector<Vec3> n = vertex_normals(m);
  for (uint32_t v = 0; v < m.vertex_count(); ++v) m.positions[v] += sigma * r.normal() * n[v];
  return {{"sigma", sigma / H}};
}

// ---- holes ------------------------------------------------------------------------------
nlohmann::json add_holes(Rng& r, Mesh& m, std::vector<uint8_t>& parts, const BodyModel& model, float H) {
  struct Spot {
    const char* name;
    Vec3 at;
    float lo, hi;
  };
  const std::array<Spot, 6> spots{{
      {"head_top", model.joints[Joint::HeadTop] + Vec3(0, 0.02f * H, 0), 0.02f, 0.05f},
      {"left_sole", model.soles[0], 0.015f, 0.035f},
      {"right_sole", model.soles[1], 0.015f, 0.035f},
      {"left_armpit", model.armpits[0], 0.015f, 0.035f},
      {"right_armpit", model.armpits[1], 0.015f, 0.035f},
      {"crotch", model.crotch, 0.015f, 0.035f},
  }};
  std::array<bool, 6> chosen;
  bool any = false;
  for (bool& c : chosen) any |= (c = r.chance(0.5f));
  if (!any) chosen[r.below(6)] = true;
  nlohmann::json rec = nlohmann::json::array();
  std::vector<bool> drop(m.triangles.size(), false);
  for (size_t i = 0; i < spots.size(); ++i) {
    if (!chosen[i]) continue;
    const Vec3 centre = m.positions[nearest_vertex(m, spots[i].at)];
    const float radius = r.uniform(spots[i].lo, spots[i].hi) * H;
    size_t removed = 0;
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      if (drop[t]) continue;
      for (uint32_t v : m.triangles[t])
        if ((m.positions[v] - centre).norm() < radius) {
          drop[t] = true;
          ++removed;
          break;
        }
    }
    rec.push_back({{"at", spots[i].name}, {"radius", radius / H}, {"removed_triangles", removed}});
  }
  size_t kept = 0;
  for (size_t t = 0; t < m.triangles.size(); ++t)
    if (!drop[t]) m.triangles[kept++] = m.triangles[t];
  m.triangles.resize(kept);
  drop_unreferenced(m, parts);
  return rec;
}

// ---- shells -----------------------------------------------------------------------------
nlohmann::json add_shells(Rng& r, Mesh& m, std::vector<uint8_t>& parts, const BodyModel& model, float H) {
  const float overlap = r.uniform(0.01f, 0.03f) * H;
  const float waist = model.waist_height + r.uniform(-0.03f, 0.03f) * H;
  const float neck = model.joints[Joint::Neck].y() + 0.01f * H;
  const float ankle = std::max(model.joints[Joint::LeftAnkle].y(), model.joints[Joint::RightAnkle].y()) + 0.02f * H;
  const std::array<float, 2> sleeve{
      r.uniform(0.3f, 0.9f) * (model.joints[Joint::LeftWrist] - model.joints[Joint::LeftShoulder]).norm(),
      r.uniform(0.3f, 0.9f) * (model.joints[Joint::RightWrist] - model.joints[Joint::RightShoulder]).norm()};
  const std::array<Vec3, 2> shoulder{model.joints[Joint::LeftShoulder], model.joints[Joint::RightShoulder]};
  // Piece predicates on a triangle's centroid c and part p; offset along the normal.
  struct Piece {
    const char* name;
    float offset;
  };
  const std::array<Piece, 9> pieces{{{"head", 0.0f},
                                      {"shirt", 0.004f},
                                      {"left_sleeve", 0.004f},
                                      {"right_sleeve", 0.004f},
                                      {"left_hand", 0.0f},
                                      {"right_hand", 0.0f},
                                      {"trousers", 0.002f},
                                      {"left_shoe", 0.003f},
                                      {"right_shoe", 0.003f}}};
  auto in_piece = [&](size_t piece, const Vec3& c, uint8_t p) {
    const bool torso = p == uint8_t(Part::Torso);
    const int arm = p == uint8_t(Part::LeftArm) ? 0 : p == uint8_t(Part::RightArm) ? 1 : -1;
    const int leg = p == uint8_t(Part::LeftLeg) ? 0 : p == uint8_t(Part::RightLeg) ? 1 : -1;
    switch (piece) {
      case 0: return torso && c.y() > neck - overlap;
      case 1: return torso && c.y() <= neck + overlap && c.y() > waist - overlap;
      case 2: case 3: return arm == int(piece - 2) && (c - shoulder[arm]).norm() < sleeve[arm] + overlap;
      case 4: case 5: return arm == int(piece - 4) && (c - shoulder[arm]).norm() >= sleeve[arm] - overlap;
      case 6: return (torso && c.y() <= waist + overlap) || (leg >= 0 && c.y() > ankle - overlap);
      default: return leg == int(piece - 7) && c.y() <= ankle + overlap;
    }
  };
  const std::vector<Vec3> normals = vertex_normals(m);
  Mesh out;
  out.meta = m.meta;
  std::vector<uint8_t> out_parts;
  nlohmann::json rec = nlohmann::json::array();
  std::vector<uint32_t> copy(m.vertex_count());
  for (size_t piece = 0; piece < pieces.size(); ++piece) {
    std::fill(copy.begin(), copy.end(), UINT32_MAX);
    size_t count = 0;
    for (const Tri& t : m.triangles) {
      const Vec3 c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0f;
      // A triangle's part: its first vertex's (labels are smooth on the surface).
      if (!in_piece(piece, c, parts[t[0]])) continue;
      Tri nt;
      for (int k = 0; k < 3; ++k) {
        uint32_t v = t[k];
        if (copy[v] == UINT32_MAX) {
          copy[v] = out.vertex_count();
          out.positions.push_back(m.positions[v] + pieces[piece].offset * H * normals[v]);
          out_parts.push_back(parts[v]);
        }
        nt[k] = copy[v];
      }
      out.triangles.push_back(nt);
      ++count;
    }
    if (count) rec.push_back({{"piece", pieces[piece].name}, {"triangles", count}});
  }
  m = std::move(out);
  parts = std::move(out_parts);
  return {{"pieces", rec}, {"overlap", overlap / H}};
}

// ---- duplicate vertices -----------------------------------------------------------------
nlohmann::json add_duplicates(Rng& r, Mesh& m, std::vector<uint8_t>& parts, float H) {
  const int patches = 3 + int(r.below(6));
  std::vector<std::pair<Vec3, float>> balls;
  for (int i = 0; i < patches; ++i) balls.push_back({m.positions[r.below(m.vertex_count())], r.uniform(0.05f, 0.15f) * H});
  size_t soup = 0;
  const uint32_t n = m.vertex_count();
  for (Tri& t : m.triangles) {
    const Vec3 c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0f;
    bool inside = std::any_of(balls.begin(), balls.end(), [&](const auto& b) { return (c - b.first).norm() < b.second; });
    if (!inside) continue;
    for (uint32_t& v : t) {
      m.positions.push_back(m.positions[v]);
      parts.push_back(parts[v]);
      v = m.vertex_count() - 1;
    }
    ++soup;
  }
  drop_unreferenced(m, parts);
  return {{"patches", patches}, {"soup_triangles", soup}, {"vertices_before", n}};
}

// ---- skirt ------------------------------------------------------------------------------
nlohmann::json add_skirt(Rng& r, Mesh& m, std::vector<uint8_t>& parts, const BodyModel& model, float H) {
  BodyShape no_arms = model.shape;
  std::erase_if(no_arms.primitives, [](const Primitive& p) { return p.part == Part::LeftArm || p.part == Part::RightArm; });
  const BodyField body(no_arms);
  const float top = model.waist_height - r.uniform(0.0f, 0.05f) * H;
  const float knee = std::max(model.joints[Joint::LeftKnee].y(), model.joints[Joint::RightKnee].y());
  const float hem = r.uniform(knee + 0.03f * H, std::max(knee + 0.04f * H, model.crotch_height - 0.08f * H));
  const float flare = std::tan(r.uniform(5.0f, 20.0f) * kPi / 180.0f);
  const float offset = 0.006f * H;
  // Edge length like the body's.
  double edge_sum = 0.0;
  for (const Tri& t : m.triangles) edge_sum += (m.positions[t[0]] - m.positions[t[1]]).norm();
  const float edge = std::max(float(edge_sum / std::max<size_t>(1, m.triangles.size())), 1e-4f * H);
  const float z0 = model.crotch.z();
  // The body's outer radius around the vertical axis through the crotch, on a coarse
  // (angle, height) table: outermost crossing found by stepping in from 0.5 H, then
  // bisection. The skirt only needs to clear the body, not follow it finely.
  constexpr uint32_t kAngles = 128, kHeights = 48;
  std::vector<float> table(kAngles * kHeights);
  tbb::parallel_for(uint32_t(0), kAngles * kHeights, [&](uint32_t q) {
    const float angle = 2.0f * kPi * float(q % kAngles) / float(kAngles);
    const float y = top - (top - hem) * float(q / kAngles) / float(kHeights - 1);
    const Vec3 o(0, y, z0), dir(std::sin(angle), 0, std::cos(angle));
    const float step = 0.005f * H;
    float out = 0.5f * H, in = out;
    while (in > 0.0f && body.value(o + in * dir) >= 0.0f) in -= step;
    if (in <= 0.0f) { table[q] = 0.0f; return; }
    out = in + step;
    for (int it = 0; it < 12; ++it) {
      float m = 0.5f * (in + out);
      (body.value(o + m * dir) < 0.0f ? in : out) = m;
    }
    table[q] = out;
  });
  auto body_radius = [&](float y, float angle) {
    const float u = angle / (2.0f * kPi) * kAngles, v = (top - y) / (top - hem) * float(kHeights - 1);
    const uint32_t i0 = uint32_t(u) % kAngles, i1 = (i0 + 1) % kAngles;
    const uint32_t j0 = std::min(uint32_t(v), kHeights - 2), j1 = j0 + 1;
    const float fu = u - std::floor(u), fv = std::clamp(v - float(j0), 0.0f, 1.0f);
    auto at = [&](uint32_t i, uint32_t j) { return table[j * kAngles + i]; };
    return (1 - fv) * ((1 - fu) * at(i0, j0) + fu * at(i1, j0)) + fv * ((1 - fu) * at(i0, j1) + fu * at(i1, j1));
  };
  const uint32_t segments = std::clamp(uint32_t(2.0f * kPi * 0.2f * H / edge), 12u, 4096u);
  const uint32_t rings = std::clamp(uint32_t((top - hem) / edge) + 1, 2u, 4096u);
  const uint32_t base = m.vertex_count();
  std::vector<float> radius(segments, 0.0f);
  for (uint32_t j = 0; j < rings; ++j) {
    const float y = top - (top - hem) * float(j) / float(rings - 1);
    for (uint32_t i = 0; i < segments; ++i) {
      const float angle = 2.0f * kPi * float(i) / float(segments);
      const float grown = j == 0 ? 0.0f : radius[i] + (top - hem) / float(rings - 1) * flare;
      radius[i] = std::max(body_radius(y, angle) + offset, grown);
      m.positions.push_back(Vec3(radius[i] * std::sin(angle), y, z0 + radius[i] * std::cos(angle)));
      parts.push_back(kNoPart);
    }
  }
  // Quads between rings, wound so the normals point away from the axis.
  for (uint32_t j = 0; j + 1 < rings; ++j)
    for (uint32_t i = 0; i < segments; ++i) {
      const uint32_t a = base + j * segments + i, b = base + j * segments + (i + 1) % segments;
      const uint32_t c = a + segments, d = b + segments;
      m.triangles.push_back({a, c, b});
      m.triangles.push_back({b, c, d});
    }
  return {{"top", top / H}, {"hem", hem / H}, {"flare_deg", std::atan(flare) * 180.0f / kPi},
          {"triangles", 2 * (rings - 1) * segments}};
}

// ---- specks -----------------------------------------------------------------------------
nlohmann::json add_specks(Rng& r, Mesh& m, std::vector<uint8_t>& parts, const BodyField& f, float H) {
  // A unit octahedron split once 1:4 and pushed onto the sphere: 18 vertices, 32 triangles.
  Mesh blob;
  for (int a = 0; a < 3; ++a)
    for (float s : {1.0f, -1.0f}) {
      Vec3 v = Vec3::Zero();
      v[a] = s;
      blob.positions.push_back(v);
    }
  // +x 0, -x 1, +y 2, -y 3, +z 4, -z 5; faces counter-clockwise from outside.
  blob.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  {
    std::unordered_map<uint64_t, uint32_t> mid;
    std::vector<Tri> out;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto [it, fresh] = mid.emplace(edge_key(a, b), blob.vertex_count());
      if (fresh) blob.positions.push_back((blob.positions[a] + blob.positions[b]).normalized());
      return it->second;
    };
    for (const Tri& t : blob.triangles) {
      uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      out.insert(out.end(), {{t[0], ab, ca}, {ab, t[1], bc}, {ca, bc, t[2]}, {ab, bc, ca}});
    }
    blob.triangles = out;
  }
  Aabb box = bounds(m);
  const Vec3 grow = 0.1f * box.extent();
  box.lo -= grow;
  box.hi += grow;
  const int count = 5 + int(r.below(36));
  int placed = 0;
  for (int tries = 0; placed < count && tries < 50 * count; ++tries) {
    const float radius = r.uniform(0.002f, 0.01f) * H;
    const Vec3 c(r.uniform(box.lo.x(), box.hi.x()), r.uniform(box.lo.y(), box.hi.y()), r.uniform(box.lo.z(), box.hi.z()));
    if (f.value(c) < 3.0f * radius + 0.01f * H) continue;  // keep clear of the body
    const uint32_t base = m.vertex_count();
    for (const Vec3& p : blob.positions) {
      m.positions.push_back(c + radius * p);
      parts.push_back(kNoPart);
    }
    for (const Tri& t : blob.triangles) m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    ++placed;
  }
  return {{"count", placed}};
}

}  // namespace

nlohmann::json apply_artefacts(const Artefacts& which, uint64_t seed, const BodyModel& model, const BodyField& field,
                               Mesh& mesh, std::vector<uint8_t>& parts) {
  if (parts.size() != mesh.positions.size())
    throw InputError("artefacts", "vertex labels and vertices differ in number");
  const float H = model.height;
  nlohmann::json rec = nlohmann::json::object();
  // One stream per artefact, so adding one does not change the others.
  auto rng = [&](uint64_t k) { return Rng(sub_seed(seed, 0xa7e0 + k)); };
  if (which.uneven_density) { Rng r = rng(0); rec["uneven_density"] = add_uneven_density(r, mesh, parts, field, H); }
  if (which.noise) { Rng r = rng(1); rec["noise"] = add_noise(r, mesh, H); }
  if (which.holes) { Rng r = rng(2); rec["holes"] = add_holes(r, mesh, parts, model, H); }
  if (which.shells) { Rng r = rng(3); rec["shells"] = add_shells(r, mesh, parts, model, H); }
  if (which.duplicate_vertices) { Rng r = rng(4); rec["duplicate_vertices"] = add_duplicates(r, mesh, parts, H); }
  if (which.skirt) { Rng r = rng(5); rec["skirt"] = add_skirt(r, mesh, parts, model, H); }
  if (which.specks) { Rng r = rng(6); rec["specks"] = add_specks(r, mesh, parts, field, H); }
  return rec;
}

}  // namespace bodyskel
