#include <algorithm>
#include <istream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <ostream>

#include "coba/temporal/io.hpp"
#include "coba/io/json.hpp"

namespace coba::temporal {
namespace {

using nlohmann::json;

struct JsonFailure {
  std::string path;
  std::string message;
};

const json& member(const json& obj, const std::string& key, const std::string& path) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw JsonFailure{path, "missing member \"" + key + "\""};
  return *it;
}

int index_value(const json& value, const std::string& path, int n, const char* what) {
  if (!value.is_number_integer()) throw JsonFailure{path, std::string("expected ") + what + " (an integer)"};
  const auto v = value.get<long long>();
  if (v < 0 || v >= n) {
    throw JsonFailure{path, std::string(what) + " " + std::to_string(v) + " is out of range 0.." + std::to_string(n - 1)};
  }
  return static_cast<int>(v);
}

ConstraintList network_from(const json& obj, const std::string& path) {
  if (!obj.is_object()) throw JsonFailure{path, "expected a network object"};
  std::string name;
  if (const auto it = obj.find("name"); it != obj.end()) {
    if (!it->is_string()) throw JsonFailure{path + "/name", "expected a string"};
    name = it->get<std::string>();
  }
  const json& vars = member(obj, "variables", path);
  if (!vars.is_number_integer() || vars.get<long long>() < 1 || vars.get<long long>() > kMaxVariables) {
    throw JsonFailure{path + "/variables",
                      "expected the number of variables, an integer in 1.." + std::to_string(kMaxVariables)};
  }
  const int n = vars.get<int>();
  std::vector<Sort> sorts(static_cast<std::size_t>(n), Sort::Interval);
  if (const auto it = obj.find("points"); it != obj.end()) {
    if (!it->is_array()) throw JsonFailure{path + "/points", "expected an array of variable indices"};
    for (std::size_t k = 0; k < it->size(); ++k) {
      sorts[static_cast<std::size_t>(index_value((*it)[k], path + "/points/" + std::to_string(k), n, "a point index"))] =
          Sort::Point;
    }
  }
  ConstraintList net{std::move(name), std::move(sorts), {}};
  if (const auto it = obj.find("constraints"); it != obj.end()) {
    if (!it->is_array()) throw JsonFailure{path + "/constraints", "expected an array of constraints"};
    for (std::size_t k = 0; k < it->size(); ++k) {
      const std::string cpath = path + "/constraints/" + std::to_string(k);
      const json& c = (*it)[k];
      if (!c.is_object()) throw JsonFailure{cpath, "expected {\"i\": .., \"j\": .., \"relation\": [..]}"};
      const int i = index_value(member(c, "i", cpath), cpath + "/i", n, "variable index");
      const int j = index_value(member(c, "j", cpath), cpath + "/j", n, "variable index");
      if (i == j) throw JsonFailure{cpath, "a constraint must relate two distinct variables"};
      const json& rel = member(c, "relation", cpath);
      if (!rel.is_array()) throw JsonFailure{cpath + "/relation", "expected an array of relation names"};
      Relation r{};
      for (std::size_t b = 0; b < rel.size(); ++b) {
        const std::string rpath = cpath + "/relation/" + std::to_string(b);
        if (!rel[b].is_string()) throw JsonFailure{rpath, "expected a relation name (a string)"};
        const auto basic = parse_basic(net.pair(i, j), rel[b].get<std::string>());
        if (!basic) throw JsonFailure{rpath, "unknown relation \"" + rel[b].get<std::string>() + "\" for this pair"};
        r |= Relation::basic(*basic);
      }
      net.constraints.push_back({i, j, r});
    }
  }
  return net;
}

}  // namespace

ListReadResult read_json_lists(std::istream& in, std::string_view source) {
  ListReadResult result;
  result.error.source = source;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  json doc;
  if (!io::parse_json(text, doc, result.error)) return result;
  try {
    if (doc.is_array()) {
      for (std::size_t k = 0; k < doc.size(); ++k) result.networks.push_back(network_from(doc[k], "/" + std::to_string(k)));
    } else if (doc.is_object() && doc.contains("networks")) {
      const json& nets = doc["networks"];
      if (!nets.is_array()) throw JsonFailure{"/networks", "expected an array of networks"};
      for (std::size_t k = 0; k < nets.size(); ++k) {
        result.networks.push_back(network_from(nets[k], "/networks/" + std::to_string(k)));
      }
    } else {
      result.networks.push_back(network_from(doc, ""));
    }
    if (result.networks.empty()) throw JsonFailure{"", "no network found"};
  } catch (const JsonFailure& f) {
    result.networks.clear();
    result.error.path = f.path.empty() ? "/" : f.path;
    result.error.message = f.message;
  }
  return result;
}

void write_json(std::ostream& out, const std::vector<Network>& nets) {
  json doc;
  doc["networks"] = json::array();
  for (const Network& net : nets) {
    json n;
    n["name"] = net.name;
    n["variables"] = net.size();
    json points = json::array();
    for (int i = 0; i < net.size(); ++i) {
      if (net.sorts[static_cast<std::size_t>(i)] == Sort::Point) points.push_back(i);
    }
    if (!points.empty()) n["points"] = points;
    json constraints = json::array();
    for (int i = 0; i < net.size(); ++i) {
      for (int j = i + 1; j < net.size(); ++j) {
        const Relation r = net.at(i, j);
        if (r == Relation::universal(net.pair(i, j))) continue;
        json names = json::array();
        for (int b = 0; b < basic_count(net.pair(i, j)); ++b) {
          if (r.has(b)) names.push_back(std::string(basic_name(net.pair(i, j), b)));
        }
        constraints.push_back({{"i", i}, {"j", j}, {"relation", names}});
      }
    }
    n["constraints"] = constraints;
    doc["networks"].push_back(n);
  }
  out << doc.dump(1) << '\n';
}

}  // namespace coba::temporal
