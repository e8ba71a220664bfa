#include "coba/verify/gantt.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "coba/io/number.hpp"
#include "coba/model/indexed.hpp"

namespace coba::verify {
namespace {

using model::WinnerKind;

// Layout, in SVG user units (pixels).
constexpr double kMargin = 16;
constexpr double kTitleHeight = 58;  // the name and one line of subtitle
constexpr double kSubtitleLineHeight = 17;
constexpr double kSubtitleCharWidth = 7.2;  // of the 13px subtitle
constexpr double kSectionHeight = 22;
constexpr double kRowHeight = 44;
constexpr double kBarHeight = 16;
constexpr double kBarTop = 14;  // from the row's top: room for a label above the bar
constexpr double kPlotWidth = 820;
constexpr double kAxisHeight = 34;
constexpr double kCharWidth = 6.6;  // average width of a 11-12px sans-serif character
constexpr double kLineHeight = 16;
constexpr double kPointLabelHeight = 13;

constexpr const char* kRed = "#d62728";
constexpr std::array<const char*, 8> kLaneColours{"#a0cbe8", "#ffbe7d", "#8cd17d", "#f1ce63",
                                                  "#86bcb6", "#d4a6c8", "#fabfd2", "#b9b0ac"};
constexpr const char* kReserveColour = "#cfcfcf";
constexpr const char* kWindowColour = "#fff3b0";

std::string esc(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

/// Numbers in tooltips and the legend: within the checker's default tolerance.
std::string num(double x) { return io::human_number(x); }
/// Numbers drawn on the chart beside a bar: to a hundredth, which the axis cannot show finer.
std::string bar_num(double x) { return io::human_number(x, 0.01); }
std::string px(double x) { return fmt::format("{:.1f}", x); }

double text_width(std::string_view text) { return static_cast<double>(text.size()) * kCharWidth; }

/// "1,3,7": violation numbers as drawn beside bars and points.
std::string number_list(const std::vector<int>& numbers) {
  std::string out;
  for (const int n : numbers) out += (out.empty() ? "" : ",") + std::to_string(n);
  return out;
}

/// Greedy word wrap to lines of at most `width` characters (bytes; a word
/// longer than that is cut into lines of `width`, so nothing runs off).
std::vector<std::string> wrap(const std::string& text, std::size_t width) {
  width = std::max<std::size_t>(width, 1);
  std::vector<std::string> lines;
  std::string line;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t space = text.find(' ', pos);
    std::string word = text.substr(pos, space == std::string::npos ? std::string::npos : space - pos);
    pos = space == std::string::npos ? text.size() : space + 1;
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    while (word.size() > width) {  // then line is empty
      std::size_t cut = width;
      while (cut > 1 && (static_cast<unsigned char>(word[cut]) & 0xC0U) == 0x80U) --cut;  // not inside a UTF-8 character
      lines.push_back(word.substr(0, cut));
      word.erase(0, cut);
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

enum class RowKind { Section, Tree, Robot, Reserve };

struct Row {
  RowKind kind = RowKind::Robot;
  std::string label;
  int depth = 0;   ///< tree rows: indentation
  int colour = 0;  ///< robot rows: index into kLaneColours
  double top = 0;  ///< filled by the layout
  int lines = 1;   ///< sub-rows, so that overlapping bars of one lane stay apart
};

/// Invariant: row indexes rows; start < end; violations are 1-based numbers
/// into the report's list.
struct Bar {
  int row = 0;
  std::string node;
  std::string label;
  std::string tooltip;
  double start = 0;
  double end = 0;
  bool awarded = false;
  bool checked = true;
  bool partial = false;
  std::vector<int> violations;
  int line = 0;    ///< sub-row within the row
  int award = -1;  ///< the award drawn (index into the allocation's awards); -1 above the cut
};

/// A time point drawn across the chart, with the violations naming it.
struct PointMark {
  double time = 0;
  std::vector<int> violations;
  int line = 0;  ///< label line in the band above the rows
};

struct Scale {
  double t0 = 0, t1 = 1, left = 0, width = kPlotWidth;
  [[nodiscard]] double x(double t) const { return left + (t - t0) / (t1 - t0) * width; }
};

double nice_step(double span) {
  const double raw = span / 8;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / magnitude;
  return (n < 1.5 ? 1 : n < 3 ? 2 : n < 7 ? 5 : 10) * magnitude;
}

class Chart {
 public:
  Chart(const model::Instance& instance, const model::Allocation& allocation, const Report& report)
      : in_(instance), alloc_(allocation), report_(report), ix_(model::index_instance(instance)) {}

  std::string render() {
    build_rows_and_bars();
    layout();
    draw_title();
    draw_rows();
    draw_axis();
    draw_windows();
    draw_points();
    draw_bars();
    draw_milestones();
    draw_connectors();
    draw_legend();
    return fmt::format(
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
               "font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" font-size=\"12\">\n"
               "<rect x=\"0\" y=\"0\" width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n",
               px(width_), px(height_)) +
           body_ + "</svg>\n";
  }

 private:
  const model::Instance& in_;
  const model::Allocation& alloc_;
  const Report& report_;
  const model::IndexedInstance ix_;
  std::vector<Row> rows_;
  std::vector<Bar> bars_;
  std::vector<std::string> undrawn_;  ///< awards without an interval, for the legend
  Scale scale_;
  double rows_top_ = 0, rows_bottom_ = 0, legend_top_ = 0, width_ = 0, height_ = 0;
  std::vector<std::string> legend_lines_;
  std::vector<std::string> subtitle_lines_;  ///< the verdict, cost, awards and method, wrapped to the chart's width
  double title_height_ = kTitleHeight;
  std::vector<PointMark> points_;
  std::string body_;

  const model::TaskNode* find_node(const std::string& id) const {
    const auto it = ix_.ids.node.find(id);
    return it == ix_.ids.node.end() ? nullptr : &in_.tree.nodes[static_cast<std::size_t>(it->second)];
  }

  /// The violations (1-based) about award k.
  std::vector<int> violations_of_award(int k) const {
    std::vector<int> out;
    for (std::size_t v = 0; v < report_.violations.size(); ++v) {
      const auto& awards = report_.violations[v].awards;
      if (std::find(awards.begin(), awards.end(), k) != awards.end()) out.push_back(static_cast<int>(v) + 1);
    }
    return out;
  }

  /// The violations (1-based) naming `node`, for the rows of nodes above the cut.
  std::vector<int> violations_on(const std::string& node) const {
    std::vector<int> out;
    for (std::size_t k = 0; k < report_.violations.size(); ++k) {
      const auto& nodes = report_.violations[k].nodes;
      if (std::find(nodes.begin(), nodes.end(), node) != nodes.end()) out.push_back(static_cast<int>(k) + 1);
    }
    return out;
  }

  void build_rows_and_bars() {
    // Nodes above the cut, in tree order, indented by depth.
    bool tree_section = false;
    for (const NodeInterval& i : report_.intervals) {
      if (i.awarded) continue;
      if (!tree_section) {
        rows_.push_back({RowKind::Section, "nodes above the cut (hull of the children)", 0, 0, 0});
        tree_section = true;
      }
      const model::TaskNode* n = find_node(i.node);
      const int depth = ix_.nodes[static_cast<std::size_t>(ix_.ids.node.at(i.node))].depth;
      rows_.push_back({RowKind::Tree, fmt::format("{} ({})", i.node, model::to_string(n->kind)), depth, 0, 0});
      Bar bar;
      bar.row = static_cast<int>(rows_.size()) - 1;
      bar.node = i.node;
      bar.label = i.node;
      bar.start = i.start;
      bar.end = i.end;
      bar.partial = i.partial;
      bar.tooltip = fmt::format("{} {} [{}, {}]{}", model::to_string(n->kind), i.node, num(i.start), num(i.end),
                                i.partial ? " (at least: a child's interval is unknown)" : "");
      bar.violations = violations_on(i.node);
      bars_.push_back(std::move(bar));
    }
    // Lanes of the executing robots, in the instance's order, then the
    // auctioneer's reserve lane.
    std::map<std::string, int> lane_of;
    std::vector<std::string> lane_robots;
    bool reserve_lane = false;
    for (const NodeInterval& i : report_.intervals) {
      if (!i.awarded) continue;
      const model::Award& a = alloc_.awards[static_cast<std::size_t>(i.award)];
      if (a.winner == WinnerKind::Reserve) {
        reserve_lane = true;
      } else {
        lane_of.emplace(a.winner == WinnerKind::Indirect ? a.executor : a.robot, 0);
      }
    }
    for (const model::Robot& r : in_.robots) {
      if (lane_of.count(r.id) != 0) lane_robots.push_back(r.id);
    }
    if (!lane_robots.empty() || reserve_lane) rows_.push_back({RowKind::Section, "robots (executors)", 0, 0, 0});
    // (An award with an interval has a known winner: every lane is a robot of the instance.)
    for (std::size_t k = 0; k < lane_robots.size(); ++k) {
      const std::string& id = lane_robots[k];
      const model::Robot& robot = in_.robots[static_cast<std::size_t>(ix_.ids.robot.at(id))];
      rows_.push_back({RowKind::Robot, fmt::format("{} ({})", id, robot.type), 0,
                       static_cast<int>(k % kLaneColours.size()), 0});
      lane_of[id] = static_cast<int>(rows_.size()) - 1;
    }
    int reserve_row = -1;
    if (reserve_lane) {
      rows_.push_back({RowKind::Reserve, fmt::format("{} auctioneer (reserve)", in_.auction.auctioneer), 0, 0, 0});
      reserve_row = static_cast<int>(rows_.size()) - 1;
    }
    std::set<int> drawn;
    for (const NodeInterval& i : report_.intervals) {
      if (!i.awarded) continue;
      const model::Award& a = alloc_.awards[static_cast<std::size_t>(i.award)];
      drawn.insert(i.award);
      Bar bar;
      bar.row = a.winner == WinnerKind::Reserve ? reserve_row
                                                : lane_of.at(a.winner == WinnerKind::Indirect ? a.executor : a.robot);
      bar.node = a.node;
      bar.label = a.winner == WinnerKind::Indirect ? fmt::format("{} via {}", a.node, a.robot) : a.node;
      if (!i.checked) bar.label += " (unchecked)";
      bar.start = i.start;
      bar.end = i.end;
      bar.awarded = true;
      bar.checked = i.checked;
      const std::string who = a.winner == WinnerKind::Direct ? fmt::format("direct bid of {}", a.robot)
                              : a.winner == WinnerKind::Indirect
                                  ? fmt::format("indirect bid of {} for executor {}", a.robot, a.executor)
                                  : fmt::format("reserve of the auctioneer {}", in_.auction.auctioneer);
      bar.tooltip = fmt::format("{} [{}, {}]: award #{}, {}{}{}", a.node, num(i.start), num(i.end), i.award, who,
                                a.cost ? fmt::format(", cost {}", num(*a.cost)) : std::string(),
                                i.checked ? "" : " (below another award or a second award on the node: not checked)");
      bar.award = i.award;
      bar.violations = violations_of_award(i.award);
      bars_.push_back(std::move(bar));
    }
    for (std::size_t k = 0; k < alloc_.awards.size(); ++k) {
      if (drawn.count(static_cast<int>(k)) != 0) continue;
      undrawn_.push_back(
          fmt::format("award #{} on {} (no interval: unknown node or robot, no such bid, or a bad start)", k,
                      alloc_.awards[k].node));
    }
  }

  void layout() {
    double label_width = 120;
    for (const Row& r : rows_) {
      if (r.kind != RowKind::Section) label_width = std::max(label_width, text_width(r.label) + 14.0 * r.depth + 16);
    }
    scale_.left = kMargin + label_width;
    // The time domain: bars, the windows behind them, points, milestones.
    std::optional<double> lo, hi;
    auto extend = [&](double t) {
      if (!std::isfinite(t)) return;
      lo = lo ? std::min(*lo, t) : t;
      hi = hi ? std::max(*hi, t) : t;
    };
    for (const Bar& b : bars_) {
      extend(b.start);
      extend(b.end);
      if (const model::TaskNode* n = find_node(b.node)) {
        if (n->window.release) extend(*n->window.release);
        if (n->window.deadline) extend(*n->window.deadline);
      }
    }
    for (const Violation& v : report_.violations) {
      for (const double p : v.points) extend(p);
    }
    for (const MilestoneTime& m : report_.milestones) extend(m.time);
    if (!lo) {
      lo = 0.0;
      hi = 1.0;
    }
    if (*hi - *lo < 1e-9) hi = *lo + 1.0;
    const double pad = (*hi - *lo) * 0.03;
    scale_.t0 = *lo - pad;
    scale_.t1 = *hi + pad;
    width_ = scale_.left + kPlotWidth + 2 * kMargin + 40;

    assign_lines();
    place_points();
    int point_lines = 0;
    for (const PointMark& m : points_) point_lines = std::max(point_lines, m.line + 1);
    layout_subtitle();
    double y = title_height_ + kPointLabelHeight * point_lines;
    rows_top_ = y;
    for (Row& r : rows_) {
      r.top = y;
      y += r.kind == RowKind::Section ? kSectionHeight : kRowHeight * r.lines;
    }
    rows_bottom_ = y;
    legend_top_ = rows_bottom_ + kAxisHeight + 12;

    // The legend: the violations in full, wrapped to the chart's width.
    const auto chars = static_cast<std::size_t>((width_ - 2 * kMargin - 24) / kCharWidth);
    for (std::size_t k = 0; k < report_.violations.size(); ++k) {
      const std::vector<std::string> lines = wrap(report_.violations[k].describe(), chars);
      for (std::size_t l = 0; l < lines.size(); ++l) {
        legend_lines_.push_back((l == 0 ? fmt::format("{}. ", k + 1) : std::string("    ")) + lines[l]);
      }
    }
    const double legend_rows =
        2.0 + static_cast<double>(legend_lines_.size() + undrawn_.size()) + (undrawn_.empty() ? 0 : 1);
    height_ = legend_top_ + legend_rows * kLineHeight + kMargin + 8;
  }

  double bar_top(const Bar& b) const {
    return rows_[static_cast<std::size_t>(b.row)].top + kRowHeight * b.line + kBarTop;
  }

  /// The pixels a bar's drawing takes along the time axis: the bar, its label
  /// (above it when it does not fit inside), its times and its ⚠ numbers.
  std::pair<double, double> footprint(const Bar& b) const {
    const double x0 = scale_.x(b.start);
    const double x1 = std::max(x0 + 2, scale_.x(b.end));
    double right = std::max({x1, x0 + text_width(b.label) + 6, x0 + text_width(bar_num(b.start) + "–" + bar_num(b.end)) * 0.8});
    if (!b.violations.empty()) right = std::max(right, x1 + 4 + text_width("!" + number_list(b.violations)) + 4);
    return {x0, right + 4};
  }

  /// Greedy interval colouring per row: a bar goes to the first sub-row whose
  /// drawings end before its own begins.
  void assign_lines() {
    std::vector<std::vector<double>> line_ends(rows_.size());
    std::vector<std::size_t> order(bars_.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return bars_[a].start < bars_[b].start; });
    for (const std::size_t k : order) {
      Bar& b = bars_[k];
      const auto [left, right] = footprint(b);
      std::vector<double>& ends = line_ends[static_cast<std::size_t>(b.row)];
      std::size_t line = 0;
      while (line < ends.size() && ends[line] > left) ++line;
      if (line == ends.size()) ends.push_back(right);
      ends[line] = right;
      b.line = static_cast<int>(line);
    }
    for (std::size_t r = 0; r < rows_.size(); ++r)
      rows_[r].lines = std::max<int>(1, static_cast<int>(line_ends[r].size()));
  }

  /// One mark per distinct time; labels that would collide go to lower lines.
  void place_points() {
    for (std::size_t k = 0; k < report_.violations.size(); ++k) {
      for (const double p : report_.violations[k].points) {
        auto it = std::find_if(points_.begin(), points_.end(), [&](const PointMark& m) { return m.time == p; });
        if (it == points_.end()) {
          points_.push_back({p, {}, 0});
          it = points_.end() - 1;
        }
        if (std::find(it->violations.begin(), it->violations.end(), static_cast<int>(k) + 1) == it->violations.end()) {
          it->violations.push_back(static_cast<int>(k) + 1);
        }
      }
    }
    std::sort(points_.begin(), points_.end(), [](const PointMark& a, const PointMark& b) { return a.time < b.time; });
    std::vector<double> line_ends;
    for (PointMark& m : points_) {
      const double half = text_width(point_label(m)) * 0.85 / 2;
      const double left = scale_.x(m.time) - half;
      std::size_t line = 0;
      while (line < line_ends.size() && line_ends[line] > left) ++line;
      if (line == line_ends.size()) line_ends.push_back(0);
      line_ends[line] = scale_.x(m.time) + half + 6;
      m.line = static_cast<int>(line);
    }
  }

  static std::string point_label(const PointMark& m) {
    return fmt::format("{}: t={}", number_list(m.violations), num(m.time));
  }

  std::string verdict() const {
    return report_.valid() ? "VALID"
                           : fmt::format("INVALID: {} violation{}", report_.violations.size(), report_.violations.size() == 1 ? "" : "s");
  }

  /// "VALID · total cost 50 · 4 awards · method: by hand", wrapped to the
  /// chart's width (the method is free text, however long); the title grows
  /// by a line for each line past the first.
  void layout_subtitle() {
    std::string cost = report_.computed_total_cost ? fmt::format("total cost {}", num(*report_.computed_total_cost))
                                                   : std::string("total cost unknown (some award has no winning bid)");
    if (alloc_.total_cost) cost += fmt::format(" (reported {})", num(*alloc_.total_cost));
    // "method:", not "by": the bundled allocations say "by hand".
    const std::string method = alloc_.method.empty() ? std::string() : " · method: " + alloc_.method;
    const std::string text =
        fmt::format("{} · {} · {} award{}{}", verdict(), cost, alloc_.awards.size(), alloc_.awards.size() == 1 ? "" : "s", method);
    const auto chars = static_cast<std::size_t>((width_ - 2 * kMargin) / kSubtitleCharWidth);
    subtitle_lines_ = wrap(text, chars);
    title_height_ = kTitleHeight + kSubtitleLineHeight * static_cast<double>(std::max<std::size_t>(subtitle_lines_.size(), 1) - 1);
  }

  void draw_title() {
    const std::string name = in_.name.empty() ? std::string("(unnamed instance)") : in_.name;
    body_ += fmt::format("<text x=\"{}\" y=\"24\" font-size=\"17\" font-weight=\"bold\">{}</text>\n", px(kMargin),
                         esc(name));
    // The verdict starts the first line (wrap() keeps it whole: it has no space
    // that a first line of this width would break at), bold in its colour.
    const std::string head = verdict();
    for (std::size_t l = 0; l < subtitle_lines_.size(); ++l) {
      const std::string& line = subtitle_lines_[l];
      const double y = 44 + kSubtitleLineHeight * static_cast<double>(l);
      if (l == 0 && line.rfind(head, 0) == 0) {
        body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"13\"><tspan font-weight=\"bold\" fill=\"{}\">{}</tspan>{}</text>\n",
                             px(kMargin), px(y), report_.valid() ? "#2ca02c" : kRed, esc(head), esc(line.substr(head.size())));
      } else {
        body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"13\">{}</text>\n", px(kMargin), px(y), esc(line));
      }
    }
  }

  void draw_rows() {
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const Row& r = rows_[k];
      if (r.kind == RowKind::Section) {
        body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" font-style=\"italic\" fill=\"#666\">{}</text>\n",
                             px(kMargin), px(r.top + 15), esc(r.label));
        body_ += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#bbb\"/>\n", px(scale_.left),
                             px(r.top + 11), px(scale_.left + scale_.width), px(r.top + 11));
        continue;
      }
      if (k % 2 == 0) {
        body_ += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#f6f6f6\"/>\n", px(kMargin),
                             px(r.top), px(scale_.left + scale_.width - kMargin), px(kRowHeight * r.lines));
      }
      body_ += fmt::format("<text x=\"{}\" y=\"{}\"{}>{}</text>\n", px(kMargin + 14.0 * r.depth),
                           px(r.top + kBarTop + kBarHeight - 4), r.kind == RowKind::Tree ? "" : " font-weight=\"bold\"",
                           esc(r.label));
    }
  }

  void draw_axis() {
    const double bottom = rows_bottom_;
    const double step = nice_step(scale_.t1 - scale_.t0);
    body_ += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#333\"/>\n", px(scale_.left),
                         px(bottom), px(scale_.left + scale_.width), px(bottom));
    for (double t = std::ceil(scale_.t0 / step) * step; t <= scale_.t1; t += step) {
      const double x = scale_.x(t);
      const double shown = std::abs(t) < step * 1e-9 ? 0.0 : t;  // no "-0" or 1e-17 labels
      body_ += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#e2e2e2\"/>\n", px(x),
                           px(rows_top_), px(bottom));
      body_ += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#333\"/>\n", px(x), px(bottom),
                           px(bottom + 5));
      body_ += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n", px(x),
                           px(bottom + 18), esc(fmt::format("{:.6g}", shown)));
    }
    body_ += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" font-size=\"11\" fill=\"#666\">time</text>\n",
                         px(scale_.left + scale_.width), px(bottom + 31));
  }

  /// The node windows, light, behind the bars of their rows.
  void draw_windows() {
    for (const Bar& b : bars_) {
      const model::TaskNode* n = find_node(b.node);
      if (n == nullptr || n->window.empty()) continue;
      const double x0 = scale_.x(n->window.release.value_or(scale_.t0));
      const double x1 = scale_.x(n->window.deadline.value_or(scale_.t1));
      const double top = bar_top(b) - 3;
      body_ += fmt::format(
          "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"0.8\" stroke=\"#d8c35a\" "
          "stroke-dasharray=\"3,2\"><title>{}</title></rect>\n",
          px(x0), px(top), px(std::max(1.0, x1 - x0)), px(kBarHeight + 6), kWindowColour,
          esc(fmt::format("window of {}: [{}, {}]", b.node, n->window.release ? num(*n->window.release) : "-",
                          n->window.deadline ? num(*n->window.deadline) : "-")));
    }
  }

  /// Time points of violations: red dashed lines across the chart, labelled above it.
  void draw_points() {
    for (const PointMark& m : points_) {
      const double x = scale_.x(m.time);
      const double label_y = title_height_ + kPointLabelHeight * (m.line + 1) - 3;
      body_ += fmt::format(
          "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"{3}\" stroke-width=\"1.2\" "
          "stroke-dasharray=\"5,3\"/>\n",
          px(x), px(label_y + 2), px(rows_bottom_), kRed);
      body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"10\" fill=\"{}\" text-anchor=\"middle\">{}</text>\n",
                           px(x), px(label_y), kRed, esc(point_label(m)));
    }
  }

  void draw_bars() {
    for (const Bar& b : bars_) {
      const Row& row = rows_[static_cast<std::size_t>(b.row)];
      const double x0 = scale_.x(b.start);
      const double x1 = scale_.x(b.end);
      const double w = std::max(2.0, x1 - x0);
      const double top = bar_top(b);
      const bool bad = !b.violations.empty();
      const char* fill = !b.awarded                     ? "#ffffff"
                         : row.kind == RowKind::Reserve ? kReserveColour
                                                        : kLaneColours[static_cast<std::size_t>(row.colour)];
      const std::string stroke =
          bad ? fmt::format("stroke=\"{}\" stroke-width=\"2.5\"", kRed)
              : std::string(b.awarded ? "stroke=\"#555\" stroke-width=\"1\"" : "stroke=\"#555\" stroke-width=\"1.5\"");
      const std::string dash = (b.partial || !b.checked) ? " stroke-dasharray=\"4,2\"" : "";
      const std::string opacity = b.checked ? "" : " fill-opacity=\"0.45\"";
      body_ += fmt::format("<g><title>{}</title>\n", esc(b.tooltip));
      body_ += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" rx=\"2\" fill=\"{}\"{} {}{}/>\n", px(x0),
                           px(top), px(w), px(kBarHeight), fill, opacity, stroke, dash);
      // The label inside the bar when it fits, above it otherwise.
      const double label_w = text_width(b.label);
      if (label_w + 6 <= w) {
        body_ += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">{}</text>\n",
                             px(x0 + w / 2), px(top + kBarHeight - 4), esc(b.label));
      } else {
        body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\">{}</text>\n", px(x0), px(top - 3), esc(b.label));
      }
      body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"9\" fill=\"#555\">{}–{}</text>\n", px(x0),
                           px(top + kBarHeight + 10), esc(bar_num(b.start)), esc(bar_num(b.end)));
      draw_earliest_starts(b, top);
      if (bad) {
        const std::string list = number_list(b.violations);
        body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" font-weight=\"bold\" fill=\"{}\">⚠{}</text>\n",
                             px(x0 + w + 4), px(top + kBarHeight - 4), kRed, esc(list));
      }
      body_ += "</g>\n";
    }
  }

  /// An early start: a red tick across the bar at the earliest start its
  /// bid or reserve allows (the violation's time point), a marker above it,
  /// the time in its tooltip (and on the violation's dashed line).
  void draw_earliest_starts(const Bar& b, double top) {
    for (const int k : b.violations) {
      const Violation& v = report_.violations[static_cast<std::size_t>(k - 1)];
      if (v.rule != rule::kEarlyStart || v.points.empty()) continue;
      const double x = scale_.x(v.points.front());
      body_ += fmt::format(
          "<g class=\"earliest-start\"><title>{}</title><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" "
          "stroke-width=\"2.5\"/><path d=\"M {} {} l -4 -5 l 8 0 z\" fill=\"{}\"/></g>\n",
          esc(fmt::format("{}: earliest start {} ({}. {})", b.node, num(v.points.front()), k, v.rule)), px(x), px(top - 4), px(x),
          px(top + kBarHeight + 4), kRed, px(x), px(top - 4), kRed);
    }
  }

  void draw_milestones() {
    for (const MilestoneTime& m : report_.milestones) {
      const Bar* owner = nullptr;
      for (const Bar& b : bars_) {
        if (b.node == m.owner && !b.awarded) owner = &b;
      }
      if (owner == nullptr) continue;
      const double x = scale_.x(m.time);
      const double y = bar_top(*owner) + kBarHeight / 2;
      const char* how = m.source == MilestoneSource::Fixed   ? "fixed"
                        : m.source == MilestoneSource::Given ? "given"
                                                             : "found";
      body_ += fmt::format(
          "<g><title>{}</title><path d=\"M {} {} l 6 6 l -6 6 l -6 -6 z\" fill=\"#6a3d9a\"/>"
          "<text x=\"{}\" y=\"{}\" font-size=\"10\" fill=\"#6a3d9a\">{}</text></g>\n",
          esc(fmt::format("milestone {} of {} at {} ({})", m.milestone, m.owner, num(m.time), how)), px(x), px(y - 6),
          px(x + 5), px(y - kBarHeight / 2 - 4), esc(fmt::format("{} @{}", m.milestone, num(m.time))));
    }
  }

  /// The bar that stands for `node` in violation v: its row above the cut, or
  /// the bar of one of the violation's awards on it.
  const Bar* bar_for(const Violation& v, const std::string& node) const {
    for (const Bar& b : bars_) {
      if (b.node != node) continue;
      if (!b.awarded || std::find(v.awards.begin(), v.awards.end(), b.award) != v.awards.end()) return &b;
    }
    return nullptr;
  }

  /// Violations that relate intervals to each other get red arcs between them.
  void draw_connectors() {
    // One arc per pair of bars, labelled with every violation relating them.
    std::vector<std::pair<std::pair<const Bar*, const Bar*>, std::string>> arcs;
    for (std::size_t k = 0; k < report_.violations.size(); ++k) {
      const Violation& v = report_.violations[k];
      if (v.rule != rule::kAllen && v.rule != rule::kReserveOverlap && v.rule != rule::kCutTwoAwardsOnPath &&
          v.rule != rule::kCutOrTwoBranches) {
        continue;
      }
      std::vector<const Bar*> ends;
      for (const std::string& n : v.nodes) {
        if (const Bar* b = bar_for(v, n); b != nullptr && std::find(ends.begin(), ends.end(), b) == ends.end())
          ends.push_back(b);
      }
      for (std::size_t e = 0; e + 1 < ends.size(); ++e) {
        const std::pair<const Bar*, const Bar*> key{std::min(ends[e], ends[e + 1]), std::max(ends[e], ends[e + 1])};
        auto it = std::find_if(arcs.begin(), arcs.end(), [&](const auto& arc) { return arc.first == key; });
        if (it == arcs.end()) {
          arcs.emplace_back(key, std::to_string(k + 1));
        } else {
          it->second += "," + std::to_string(k + 1);
        }
      }
    }
    for (const auto& [ends, label] : arcs) {
      const Bar& a = *ends.first;
      const Bar& b = *ends.second;
      // From the bars' left ends, bowed to the left: the labels sit inside and
      // the ⚠ numbers right of the bars.
      const double ax = scale_.x(a.start) + 3;
      const double bx = scale_.x(b.start) + 3;
      const double ay = bar_top(a) + kBarHeight / 2;
      const double by = bar_top(b) + kBarHeight / 2;
      const double cx = std::min(ax, bx) - 18 - std::abs(ay - by) * 0.25;
      const double cy = (ay + by) / 2 - (ay == by ? 24.0 : 0.0);
      body_ += fmt::format(
          "<path d=\"M {} {} Q {} {} {} {}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\" "
          "stroke-dasharray=\"6,3\"/>\n",
          px(ax), px(ay), px(cx), px(cy), px(bx), px(by), kRed);
      const double mx = 0.25 * ax + 0.5 * cx + 0.25 * bx;  // the curve's midpoint
      const double my = 0.25 * ay + 0.5 * cy + 0.25 * by;
      const double w = std::max(16.0, text_width(label) * 0.9 + 6);
      body_ += fmt::format(
          "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"16\" rx=\"8\" fill=\"white\" stroke=\"{}\"/><text x=\"{}\" "
          "y=\"{}\" text-anchor=\"middle\" font-size=\"10\" font-weight=\"bold\" fill=\"{}\">{}</text>\n",
          px(mx - w / 2), px(my - 8), px(w), kRed, px(mx), px(my + 3.5), kRed, esc(label));
    }
  }

  void draw_legend() {
    double y = legend_top_;
    if (report_.violations.empty()) {
      body_ += fmt::format(
          "<text x=\"{}\" y=\"{}\" fill=\"#2ca02c\">No violations: every rule of coba verify holds (ε = {}).</text>\n",
          px(kMargin), px(y), esc(num(report_.epsilon)));
    } else {
      body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\" fill=\"{}\">Violations (ε = {})</text>\n",
                           px(kMargin), px(y), kRed, esc(num(report_.epsilon)));
    }
    y += kLineHeight;
    for (const std::string& line : legend_lines_) {
      body_ += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\" xml:space=\"preserve\">{}</text>\n", px(kMargin + 8),
                           px(y), kRed, esc(line));
      y += kLineHeight;
    }
    if (!undrawn_.empty()) {
      body_ += fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">Not drawn</text>\n", px(kMargin), px(y));
      y += kLineHeight;
      for (const std::string& line : undrawn_) {
        body_ += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", px(kMargin + 8), px(y), esc(line));
        y += kLineHeight;
      }
    }
    // Key.
    body_ += fmt::format(
        "<rect x=\"{0}\" y=\"{1}\" width=\"22\" height=\"10\" fill=\"{2}\" stroke=\"#d8c35a\" "
        "stroke-dasharray=\"3,2\"/>"
        "<text x=\"{3}\" y=\"{4}\" font-size=\"11\" fill=\"#555\">node window [release, deadline]</text>"
        "<rect x=\"{5}\" y=\"{1}\" width=\"22\" height=\"10\" fill=\"white\" stroke=\"#555\" stroke-dasharray=\"4,2\"/>"
        "<text x=\"{6}\" y=\"{4}\" font-size=\"11\" fill=\"#555\">partial hull or unchecked award</text>"
        "<rect x=\"{7}\" y=\"{1}\" width=\"22\" height=\"10\" fill=\"white\" stroke=\"{8}\" stroke-width=\"2.5\"/>"
        "<text x=\"{9}\" y=\"{4}\" font-size=\"11\" fill=\"#555\">involved in a violation (⚠ numbers above)</text>\n",
        px(kMargin), px(y - 4), kWindowColour, px(kMargin + 28), px(y + 5), px(kMargin + 250), px(kMargin + 278),
        px(kMargin + 490), kRed, px(kMargin + 518));
  }
};

}  // namespace

std::string render_gantt_svg(const model::Instance& instance, const model::Allocation& allocation,
                             const Report& report) {
  return Chart(instance, allocation, report).render();
}

}  // namespace coba::verify
