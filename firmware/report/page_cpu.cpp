// SPDX-License-Identifier: MIT
// CPU per task: the scheduler statistics from the flight recorder's task records and from
// a sim summary's `cpu` object, and the per-frame perception cost of replay logs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "firmware/report/metrics.h"
#include "firmware/report/page.h"
#include "firmware/report/svg.h"

namespace lrnav::report {
namespace {

struct TaskRow {
  std::string name;
  std::vector<std::pair<std::string, double>> fields;  // numeric fields in order
  double mean = std::numeric_limits<double>::quiet_NaN(), max = -1;
};

double first_of(const Json& o, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (const Json* v = o.find(k); v && v->is_number()) return v->num;
  return std::numeric_limits<double>::quiet_NaN();
}

bool task_of(const std::string& name, const Json& o, TaskRow& row) {
  if (o.type != Json::Type::object) return false;
  row.name = name;
  for (const auto& [k, v] : o.members)
    if (v.is_number()) row.fields.emplace_back(k, v.num);
  row.mean = first_of(o, {"mean_us", "avg_us", "mean", "average_us"});
  const double mx = first_of(o, {"max_us", "max"});
  row.max = std::isfinite(mx) ? mx : -1;
  return true;
}

// The scheduler statistics in a summary's `cpu`: an array of task objects (named by
// "name" or "task"), an object of task name -> object, or either under "tasks".
std::vector<TaskRow> cpu_tasks(const Json& cpu, const std::string& file, Notes& notes) {
  std::vector<TaskRow> rows;
  const Json* list = &cpu;
  if (const Json* t = cpu.find("tasks")) list = t;
  if (list->type == Json::Type::array) {
    for (size_t i = 0; i < list->items.size(); ++i) {
      const Json& o = list->items[i];
      std::string name = "task " + std::to_string(i + 1);
      if (const Json* n = o.find("name"); n && n->type == Json::Type::string) name = n->str;
      else if (const Json* n2 = o.find("task"); n2 && n2->type == Json::Type::string) name = n2->str;
      TaskRow r;
      if (task_of(name, o, r)) rows.push_back(std::move(r));
      else notes.add(file, 0, "cpu: entry " + std::to_string(i + 1) + " is not an object; skipped");
    }
  } else if (list->type == Json::Type::object) {
    for (const auto& [k, v] : list->members) {
      TaskRow r;
      if (task_of(k, v, r)) rows.push_back(std::move(r));
    }
  }
  if (rows.empty()) notes.add(file, 0, "cpu: no per-task statistics found (expected an array or object of tasks)");
  return rows;
}

std::string task_table(const std::vector<TaskRow>& rows) {
  std::vector<std::string> keys;
  for (const TaskRow& r : rows)
    for (const auto& f : r.fields)
      if (std::find(keys.begin(), keys.end(), f.first) == keys.end()) keys.push_back(f.first);
  std::vector<std::string> header = {"task"};
  header.insert(header.end(), keys.begin(), keys.end());
  std::vector<std::vector<std::string>> body;
  for (const TaskRow& r : rows) {
    std::vector<std::string> line = {r.name};
    for (const std::string& k : keys) {
      std::string v = "—";
      for (const auto& f : r.fields)
        if (f.first == k) v = fmt(f.second, 6);
      line.push_back(v);
    }
    body.push_back(std::move(line));
  }
  return html_table(header, body);
}

std::vector<Bar> bars_of(const std::vector<TaskRow>& rows) {
  std::vector<Bar> b;
  for (const TaskRow& r : rows)
    if (std::isfinite(r.mean)) b.push_back({r.name, r.mean, r.max});
  return b;
}

}  // namespace

std::string section_cpu(const Inputs& in, Notes& notes) {
  std::string s;
  size_t k = 0;
  for (const FlightLog& f : in.flights) {
    const Columns& t = f.tasks;
    if (t.n == 0) continue;
    // Last record of each task (the statistics are cumulative).
    std::map<std::string, size_t> last;
    std::vector<std::string> order;
    for (size_t i = 0; i < t.n; ++i) {
      const std::string n = t.str("task", i);
      if (!last.count(n)) order.push_back(n);
      last[n] = i;
    }
    std::vector<TaskRow> rows;
    for (const std::string& n : order) {
      const size_t i = last[n];
      TaskRow r;
      r.name = n.empty() ? "(unnamed)" : n;
      for (const char* key : {"count", "overruns", "skips", "mean_us", "max_us"}) r.fields.emplace_back(key, t.at(key, i));
      r.mean = t.at("mean_us", i);
      r.max = std::isfinite(t.at("max_us", i)) ? t.at("max_us", i) : -1;
      rows.push_back(std::move(r));
    }
    s += "<h3>Scheduler tasks, flight recorder " + esc(f.file) + " (last record of each task)</h3>";
    s += render_bars("cpu-flight" + std::to_string(k), "CPU per task: mean and max per run", "µs", bars_of(rows));
    s += task_table(rows);
    // Mean over time when a task has several records.
    Plot p;
    p.id = "cpu-flight" + std::to_string(k) + "-time";
    p.title = "Mean CPU per task over time";
    p.xlabel = "t (s)";
    p.ylabel = "µs";
    p.height = 220;
    for (size_t q = 0; q < order.size(); ++q) {
      Series se{order[q], palette(q), {}, {}, Series::Style::line, 1.5, false};
      for (size_t i = 0; i < t.n; ++i)
        if (t.str("task", i) == order[q]) {
          se.x.push_back(t.at("t_s", i));
          se.y.push_back(t.at("mean_us", i));
        }
      if (se.x.size() > 1) p.series.push_back(std::move(se));
    }
    if (!p.series.empty()) s += render_plot(p);
    ++k;
  }
  k = 0;
  for (const Summary& sm : in.summaries) {
    s += "<h3>Sim summary " + esc(sm.file) + "</h3>";
    std::vector<std::vector<std::string>> fig;
    if (sm.json.type == Json::Type::object)
      for (const auto& [key, v] : sm.json.members) {
        if (v.is_number()) fig.push_back({key, fmt(v.num, 6)});
        else if (v.type == Json::Type::string) fig.push_back({key, v.str});
        else if (v.type == Json::Type::boolean) fig.push_back({key, v.b ? "true" : "false"});
      }
    if (!fig.empty()) s += html_table({"figure", "value"}, fig);
    const Json* cpu = sm.json.find("cpu");
    if (!cpu) {
      notes.add(sm.file, 0, "summary has no 'cpu' member: no per-task CPU from it");
      continue;
    }
    const std::vector<TaskRow> rows = cpu_tasks(*cpu, sm.file, notes);
    if (rows.empty()) continue;
    const std::vector<Bar> bars = bars_of(rows);
    if (!bars.empty()) s += render_bars("cpu-summary" + std::to_string(k++), "CPU per task (scheduler statistics)", "µs", bars);
    s += task_table(rows);
  }
  k = 0;
  for (const ReplayLog& r : in.replays) {
    const std::vector<double>* p = r.c.get("proc_us");
    if (!p) continue;
    std::vector<double> proc, gated;
    for (size_t i = 0; i < r.c.n; ++i) {
      if (!std::isfinite((*p)[i])) continue;
      const double g = r.c.at("gated", i), v = r.c.at("valid", i);
      ((std::isfinite(g) && g != 0) || (std::isfinite(v) && v == 0) ? gated : proc).push_back((*p)[i]);
    }
    std::vector<Bar> bars;
    std::vector<std::vector<std::string>> rows;
    auto add = [&](const std::string& name, const std::vector<double>& v) {
      if (v.empty()) return;
      double sum = 0;
      for (double e : v) sum += e;
      const double mean = sum / static_cast<double>(v.size()), mx = *std::max_element(v.begin(), v.end());
      bars.push_back({name, mean, mx});
      rows.push_back({name, std::to_string(v.size()), fmt(mean, 4), fmt(percentile(v, 0.5), 4), fmt(percentile(v, 0.95), 4),
                      fmt(mx, 4)});
    };
    add("full frame", proc);
    add("gated/invalid frame", gated);
    if (bars.empty()) continue;
    s += "<h3>Perception per frame, replay " + esc(r.c.file) + "</h3>";
    s += render_bars("cpu-replay" + std::to_string(k++), "Perception CPU per frame (proc_us)", "µs", bars);
    s += html_table({"frames", "count", "mean µs", "median µs", "p95 µs", "max µs"}, rows);
  }
  if (s.empty()) return "";
  return "<section id=\"cpu\"><h2>CPU per task</h2>" + s + "</section>";
}

}  // namespace lrnav::report
