#include "export/preview_svg.h"

#include "core/error.h"
#include "io/file_util.h"
#include "io/number_text.h"

#include <Eigen/Geometry>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <ostream>

namespace bodyskel {

namespace {

constexpr uint8_t kEmpty = 255;
constexpr int kLabels = kPartCount + 1;  // the parts, then unlabelled vertices
constexpr std::array<const char*, kLabels> kColors = {"#8da0cb", "#fc8d62", "#66c2a5", "#e78ac3", "#a6d854", "#bbbbbb"};
constexpr float kMargin = 10.0f;  // pixels around the body: joints may lie outside it
constexpr float kGap = 20.0f;     // pixels between the views

struct Point2 {
  float x, y;
};

// One orthographic view: screen x along `right`, screen y down along -up, depth towards
// the viewer along `towards`.
struct View {
  Vec3 right, up, towards;
  float x0 = 0, top = 0, scale = 1;  // pixel = ((p.right - x0) * scale, (top - p.up) * scale) + margin
  int width = 0, height = 0;
  Point2 project(const Vec3& p) const {
    return {(p.dot(right) - x0) * scale + kMargin, (top - p.dot(up)) * scale + kMargin};
  }
};

// Per-pixel label of the nearest triangle (kEmpty where no triangle covers the centre).
std::vector<uint8_t> rasterise(const View& view, const RigInput& rig) {
  const Mesh& mesh = *rig.mesh;
  std::vector<uint8_t> label(static_cast<size_t>(view.width) * view.height, kEmpty);
  std::vector<float> depth(label.size(), -std::numeric_limits<float>::infinity());
  std::vector<Point2> screen(mesh.positions.size());
  std::vector<float> z(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    screen[v] = view.project(mesh.positions[v]);
    z[v] = mesh.positions[v].dot(view.towards);
  }
  for (const Tri& t : mesh.triangles) {
    const Point2 a = screen[t[0]], b = screen[t[1]], c = screen[t[2]];
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (!(std::abs(area) > 1e-12f)) continue;
    const int x_lo = std::max(0, static_cast<int>(std::ceil(std::min({a.x, b.x, c.x}) - 0.5f)));
    const int x_hi = std::min(view.width - 1, static_cast<int>(std::floor(std::max({a.x, b.x, c.x}) - 0.5f)));
    const int y_lo = std::max(0, static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}) - 0.5f)));
    const int y_hi = std::min(view.height - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}) - 0.5f)));
    if (x_lo > x_hi || y_lo > y_hi) continue;
    // The triangle's label: the part two of its corners share, else its first corner's.
    const uint8_t p0 = vertex_part_of(rig, t[0]), p1 = vertex_part_of(rig, t[1]), p2 = vertex_part_of(rig, t[2]);
    const uint8_t part = (p1 == p2 && p1 != p0) ? p1 : p0;
    const uint8_t lab = part == kNoPart ? static_cast<uint8_t>(kPartCount) : part;
    for (int y = y_lo; y <= y_hi; ++y)
      for (int x = x_lo; x <= x_hi; ++x) {
        const float px = x + 0.5f, py = y + 0.5f;
        const float wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
        const float wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
        const float wc = 1.0f - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const float d = wa * z[t[0]] + wb * z[t[1]] + wc * z[t[2]];
        const size_t i = static_cast<size_t>(y) * view.width + x;
        if (d > depth[i]) {
          depth[i] = d;
          label[i] = lab;
        }
      }
  }
  return label;
}

using Loop = std::vector<std::array<int, 2>>;

// Boundary loops of the pixels labelled `lab`, clockwise on screen around regions (holes
// the other way), as corner points where the direction changes.
std::vector<Loop> trace_region(const std::vector<uint8_t>& label, int width, int height, uint8_t lab) {
  const auto is = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < width && y < height && label[static_cast<size_t>(y) * width + x] == lab;
  };
  const int stride = width + 1;
  struct Edge {
    int from, to, next_out = -1;
    bool used = false;
  };
  std::vector<Edge> edges;
  std::vector<int> first_out(static_cast<size_t>(stride) * (height + 1), -1);
  const auto add = [&](int x0, int y0, int x1, int y1) {
    const int from = y0 * stride + x0;
    edges.push_back({from, y1 * stride + x1, first_out[from]});
    first_out[from] = static_cast<int>(edges.size() - 1);
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!is(x, y)) continue;
      if (!is(x, y - 1)) add(x, y, x + 1, y);
      if (!is(x + 1, y)) add(x + 1, y, x + 1, y + 1);
      if (!is(x, y + 1)) add(x + 1, y + 1, x, y + 1);
      if (!is(x - 1, y)) add(x, y + 1, x, y);
    }
  std::vector<Loop> loops;
  for (size_t start = 0; start < edges.size(); ++start) {
    if (edges[start].used) continue;
    Loop loop;
    int e = static_cast<int>(start);
    while (e >= 0) {
      edges[e].used = true;
      loop.push_back({edges[e].from % stride, edges[e].from / stride});
      if (edges[e].to == edges[start].from) break;
      int next = first_out[edges[e].to];
      while (next >= 0 && edges[next].used) next = edges[next].next_out;
      e = next;
    }
    // Keep the corners only.
    Loop corners;
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      const auto& p = loop[(i + n - 1) % n];
      const auto& q = loop[i];
      const auto& r = loop[(i + 1) % n];
      if ((q[0] - p[0]) * (r[1] - q[1]) != (q[1] - p[1]) * (r[0] - q[0])) corners.push_back(q);
    }
    if (corners.size() >= 3) loops.push_back(std::move(corners));
  }
  return loops;
}

// Douglas-Peucker on points[first..last] (inclusive); marks the kept points.
template <typename P>
void douglas_peucker(const std::vector<P>& points, size_t first, size_t last, float tolerance,
                     std::vector<char>& keep) {
  if (last <= first + 1) return;
  const float ax = points[first][0], ay = points[first][1];
  const float dx = points[last][0] - ax, dy = points[last][1] - ay;
  const float len = std::hypot(dx, dy);
  float worst = -1;
  size_t worst_i = first;
  for (size_t i = first + 1; i < last; ++i) {
    const float px = points[i][0] - ax, py = points[i][1] - ay;
    const float d = len > 0 ? std::abs(dx * py - dy * px) / len : std::hypot(px, py);
    if (d > worst) {
      worst = d;
      worst_i = i;
    }
  }
  if (worst <= tolerance) return;
  keep[worst_i] = 1;
  douglas_peucker(points, first, worst_i, tolerance, keep);
  douglas_peucker(points, worst_i, last, tolerance, keep);
}

// A closed loop: split at the point farthest from the first, simplify both halves.
Loop simplify_loop(const Loop& loop, float tolerance) {
  size_t far = 0;
  float far_d = -1;
  for (size_t i = 1; i < loop.size(); ++i) {
    const float d = std::hypot(static_cast<float>(loop[i][0] - loop[0][0]), static_cast<float>(loop[i][1] - loop[0][1]));
    if (d > far_d) {
      far_d = d;
      far = i;
    }
  }
  Loop closed = loop;
  closed.push_back(loop[0]);
  std::vector<char> keep(closed.size(), 0);
  keep[0] = keep[far] = 1;
  douglas_peucker(closed, 0, far, tolerance, keep);
  douglas_peucker(closed, far, closed.size() - 1, tolerance, keep);
  Loop out;
  for (size_t i = 0; i + 1 < closed.size(); ++i)
    if (keep[i]) out.push_back(closed[i]);
  return out;
}

std::vector<Point2> simplify_polyline(const std::vector<Point2>& points, float tolerance) {
  if (points.size() < 3) return points;
  std::vector<std::array<float, 2>> p(points.size());
  for (size_t i = 0; i < points.size(); ++i) p[i] = {points[i].x, points[i].y};
  std::vector<char> keep(points.size(), 0);
  keep.front() = keep.back() = 1;
  douglas_peucker(p, 0, p.size() - 1, tolerance, keep);
  std::vector<Point2> out;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i]) out.push_back(points[i]);
  return out;
}

void append_point(std::string& out, Point2 p) {
  append_rounded(out, p.x, 1);
  out += ',';
  append_rounded(out, p.y, 1);
}

// The SVG of one view, in its own pixel frame.
std::string render_view(const View& view, const RigInput& rig, const PreviewSvgOptions& options, const char* title) {
  const std::vector<uint8_t> label = rasterise(view, rig);
  std::string out;
  out += "<text x=\"4\" y=\"12\">";
  out += title;
  out += "</text>\n";
  for (int lab = 0; lab < kLabels; ++lab) {
    const std::vector<Loop> loops = trace_region(label, view.width, view.height, static_cast<uint8_t>(lab));
    if (loops.empty()) continue;
    out += "<path fill=\"";
    out += kColors[lab];
    out += "\" d=\"";
    for (const Loop& loop : loops) {
      const Loop simple = simplify_loop(loop, options.tolerance);
      for (size_t i = 0; i < simple.size(); ++i) {
        out += i == 0 ? 'M' : ' ';
        out += std::to_string(simple[i][0]);
        out += ',';
        out += std::to_string(simple[i][1]);
      }
      out += 'Z';
    }
    out += "\"><title>";
    out += lab < kPartCount ? std::string(part_name(static_cast<Part>(lab))) : "unlabelled";
    out += "</title></path>\n";
  }
  out += "<g class=\"c\">\n";
  for (const auto& line : rig.curve_skeleton) {
    std::vector<Point2> pts;
    for (const Vec3& p : line) pts.push_back(view.project(p));
    pts = simplify_polyline(pts, options.tolerance);
    if (pts.size() < 2) continue;
    out += "<polyline points=\"";
    for (size_t i = 0; i < pts.size(); ++i) {
      if (i) out += ' ';
      append_point(out, pts[i]);
    }
    out += "\"/>\n";
  }
  out += "</g>\n<g class=\"b\">\n";
  for (int j = 0; j < kJointCount; ++j) {
    const auto parent = joint_parent(static_cast<Joint>(j));
    if (!parent) continue;
    const Point2 a = view.project(rig.joints[*parent]), b = view.project(rig.joints.position[j]);
    out += "<line x1=\"";
    append_rounded(out, a.x, 1);
    out += "\" y1=\"";
    append_rounded(out, a.y, 1);
    out += "\" x2=\"";
    append_rounded(out, b.x, 1);
    out += "\" y2=\"";
    append_rounded(out, b.y, 1);
    out += "\"/>\n";
  }
  out += "</g>\n<g class=\"j\">\n";
  for (int j = 0; j < kJointCount; ++j) {
    const Point2 p = view.project(rig.joints.position[j]);
    out += "<circle cx=\"";
    append_rounded(out, p.x, 1);
    out += "\" cy=\"";
    append_rounded(out, p.y, 1);
    out += "\" r=\"3\"><title>";
    out += joint_name(static_cast<Joint>(j));
    out += "</title></circle>\n";
  }
  out += "</g>\n";
  return out;
}

}  // namespace

void write_preview_svg(const std::string& path, const RigInput& rig, const PreviewSvgOptions& options) {
  check_writable(path, rig);
  if (options.raster_height < 16 || options.raster_height > 8192 || !(options.tolerance >= 0.0f))
    throw OutputError(path, "preview raster_height must be in 16..8192 and tolerance >= 0");
  const RigAxes axes = rig_axes(rig);
  std::array<View, 2> views = {View{axes.left, axes.up, axes.forward}, View{axes.forward, axes.up, -axes.left}};

  // Extent of everything drawn: mesh, joints, curve skeleton.
  float up_lo = std::numeric_limits<float>::infinity(), up_hi = -up_lo;
  std::array<float, 2> x_lo = {up_lo, up_lo}, x_hi = {up_hi, up_hi};
  const auto extend = [&](const Vec3& p) {
    up_lo = std::min(up_lo, p.dot(axes.up));
    up_hi = std::max(up_hi, p.dot(axes.up));
    for (int k = 0; k < 2; ++k) {
      x_lo[k] = std::min(x_lo[k], p.dot(views[k].right));
      x_hi[k] = std::max(x_hi[k], p.dot(views[k].right));
    }
  };
  for (const Vec3& p : rig.mesh->positions) extend(p);
  for (const Vec3& p : rig.joints.position) extend(p);
  for (const auto& line : rig.curve_skeleton)
    for (const Vec3& p : line) extend(p);
  const float scale = options.raster_height / std::max(up_hi - up_lo, 1e-30f);
  for (int k = 0; k < 2; ++k) {
    views[k].x0 = x_lo[k];
    views[k].top = up_hi;
    views[k].scale = scale;
    views[k].width = static_cast<int>(std::ceil((x_hi[k] - x_lo[k]) * scale + 2 * kMargin));
    views[k].height = static_cast<int>(std::ceil(options.raster_height + 2 * kMargin));
  }
  std::array<std::string, 2> body;
  tbb::parallel_invoke([&] { body[0] = render_view(views[0], rig, options, "front"); },
                       [&] { body[1] = render_view(views[1], rig, options, "side"); });

  const float width = views[0].width + kGap + views[1].width;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 ";
  append_rounded(svg, width, 0);
  svg += ' ';
  svg += std::to_string(views[0].height);
  svg += "\" width=\"";
  append_rounded(svg, width, 0);
  svg += "\" height=\"";
  svg += std::to_string(views[0].height);
  svg += "\" font-family=\"sans-serif\" font-size=\"10\">\n<title>bodyskel preview</title>\n"
         "<style>.b line{stroke:#222;stroke-width:1.5}.c polyline{fill:none;stroke:#000;stroke-width:0.5;"
         "stroke-opacity:0.6}.j circle{fill:#fff;stroke:#c00;stroke-width:1}</style>\n"
         "<g id=\"front\">\n";
  svg += body[0];
  svg += "</g>\n<g id=\"side\" transform=\"translate(";
  append_rounded(svg, views[0].width + kGap, 0);
  svg += ",0)\">\n";
  svg += body[1];
  svg += "</g>\n</svg>\n";
  write_atomically(path, [&](std::ostream& out) { out << svg; });
}

}  // namespace bodyskel
