#include "arplace/io/catalog_yaml.hpp"

#include "arplace/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/gsm_json.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace arplace::io {
namespace {

std::string formatNumber(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: {
      std::string s = n.Scalar().substr(0, 40);
      for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
      return "'" + s + (n.Scalar().size() > 40 ? "...'" : "'");
    }
    case YAML::NodeType::Sequence: return "a sequence of " + std::to_string(n.size()) + " entries";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string location(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.is_null()) return "";
  return " (line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ")";
}

std::string join(std::string_view path, std::string_view key) {
  return path.empty() ? std::string(key) : std::string(path) + "." + std::string(key);
}

class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem, const YAML::Node& node) const {
    throw InvalidInput(source_, field, problem + location(node));
  }

  // A finite number written as a plain scalar (a quoted "0.25" is a string).
  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a number, got " + describe(n), n);
    if (n.Tag() != "?" && n.Tag() != "tag:yaml.org,2002:float" && n.Tag() != "tag:yaml.org,2002:int")
      fail(path, "expected a number, got the string " + describe(n), n);
    std::string_view t = n.Scalar();
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double v = 0.0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
    if (t.empty() || res.ptr != t.data() + t.size() || res.ec != std::errc() || !std::isfinite(v))
      fail(path, "expected a finite number, got " + describe(n), n);
    return v;
  }

  std::string name(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a string, got " + describe(n), n);
    if (n.Scalar().empty()) fail(path, "must not be empty", n);
    return n.Scalar();
  }

  // The entries of a map with unique string keys; when `allowed` is non-empty, only those keys.
  std::vector<std::pair<std::string, YAML::Node>> map(const YAML::Node& n, const std::string& path,
                                                      std::initializer_list<std::string_view> allowed) const {
    if (!n.IsMap()) fail(path, "expected a map, got " + describe(n), n);
    std::vector<std::pair<std::string, YAML::Node>> out;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar() || key.Scalar().empty())
        fail(path, "names must be non-empty strings, got " + describe(key), key);
      const std::string& k = key.Scalar();
      if (allowed.size() > 0 && std::find(allowed.begin(), allowed.end(), std::string_view(k)) == allowed.end()) {
        std::string known;
        for (std::string_view a : allowed) known += (known.empty() ? "" : ", ") + std::string(a);
        fail(join(path, k), "unknown field (known fields: " + known + ")", key);
      }
      for (const auto& e : out)
        if (e.first == k) fail(join(path, k), "duplicate name", key);
      out.emplace_back(k, it->second);
    }
    return out;
  }

 private:
  std::string_view source_;
};

const YAML::Node* lookup(const std::vector<std::pair<std::string, YAML::Node>>& entries, std::string_view key) {
  for (const auto& e : entries)
    if (e.first == key) return &e.second;
  return nullptr;
}

ModelCatalog parseRoot(const Reader& r, const YAML::Node& root,
                       std::map<std::string, std::map<Arm, std::string>>& files) {
  if (!root.IsMap()) r.fail("", "expected a map with robot_radius, types and grasps, got " + describe(root), root);
  const auto top = r.map(root, "", {"version", "robot_radius", "types", "grasps"});
  ModelCatalog catalog;

  if (const YAML::Node* v = lookup(top, "version"); v && !v->IsNull()) {
    if (!v->IsScalar() || v->Scalar() != "1") r.fail("version", "unsupported version " + describe(*v) + " (expected 1)", *v);
  }

  const YAML::Node* radius = lookup(top, "robot_radius");
  if (!radius) r.fail("robot_radius", "missing field", root);
  catalog.robotRadius = r.number(*radius, "robot_radius");
  if (!(catalog.robotRadius > 0.0))
    r.fail("robot_radius", "must be > 0 m, got " + formatNumber(catalog.robotRadius), *radius);

  const YAML::Node* grasps = lookup(top, "grasps");
  if (!grasps) r.fail("grasps", "missing field", root);
  const auto graspEntries = r.map(*grasps, "grasps", {});
  if (graspEntries.empty()) r.fail("grasps", "must name at least one grasp", *grasps);
  for (const auto& [grasp, value] : graspEntries) {
    const std::string gp = join("grasps", grasp);
    const auto arms = r.map(value, gp, {"right", "left"});
    if (arms.empty()) r.fail(gp, "needs a model file for right or left (or both)", value);
    auto& perArm = files[grasp];
    for (const auto& [armName, file] : arms)
      perArm[*armFromString(armName)] = r.name(file, join(gp, armName));
  }

  const YAML::Node* types = lookup(top, "types");
  if (!types) r.fail("types", "missing field", root);
  const auto typeEntries = r.map(*types, "types", {});
  if (typeEntries.empty()) r.fail("types", "must name at least one object type", *types);
  std::string known;
  for (const auto& g : graspEntries) known += (known.empty() ? "" : ", ") + g.first;
  for (const auto& [type, value] : typeEntries) {
    const std::string tp = join("types", type);
    if (!value.IsSequence()) r.fail(tp, "expected a sequence of grasp names, got " + describe(value), value);
    if (value.size() == 0) r.fail(tp, "must name at least one grasp", value);
    std::vector<std::string>& list = catalog.typeGrasps[type];
    std::size_t i = 0;
    for (const YAML::Node& g : value) {
      const std::string gp = tp + "[" + std::to_string(i++) + "]";
      std::string grasp = r.name(g, gp);
      if (!lookup(graspEntries, grasp)) r.fail(gp, "unknown grasp '" + grasp + "' (grasps: " + known + ")", g);
      if (std::find(list.begin(), list.end(), grasp) != list.end()) r.fail(gp, "duplicate grasp '" + grasp + "'", g);
      list.push_back(std::move(grasp));
    }
  }
  return catalog;
}

// yaml-cpp's LoadAll never ends on some inputs (a stray top-level ',' yields empty documents
// forever), so documents are counted with a capped event pass, and only the first is loaded.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The single document of `text`. @throws InvalidInput for syntax errors, no document or several
YAML::Node loadSingleDocument(const std::string& text, std::string_view source, const char* expected) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    int documents = 0;
    while (documents < 2 && parser.HandleNextDocument(counter)) ++documents;
    if (documents == 0) throw InvalidInput(source, "", std::string("empty document (expected ") + expected + ")");
    if (documents > 1)
      throw InvalidInput(source, "",
                         "expected one YAML document, found more (a '---' separator, or a stray ',' at the top level)");
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null())
      where = " at line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
    throw InvalidInput(source, "", "not valid YAML" + where + ": " + e.msg);
  }
}

}  // namespace

ModelCatalog parseCatalog(std::string_view yaml, std::string_view source,
                          std::map<std::string, std::map<Arm, std::string>>* modelFiles) {
  const Reader reader(source);
  std::map<std::string, std::map<Arm, std::string>> files;
  ModelCatalog catalog;
  try {
    catalog = parseRoot(reader, loadSingleDocument(std::string(yaml), source, "robot_radius, types and grasps"), files);
  } catch (const YAML::Exception& e) {
    throw InvalidInput(source, "", std::string("malformed YAML: ") + e.what());
  }
  if (modelFiles) *modelFiles = std::move(files);
  return catalog;
}

ModelCatalog loadCatalog(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "catalog.yaml";
  std::map<std::string, std::map<Arm, std::string>> files;
  ModelCatalog catalog = parseCatalog(readFile(file), file.string(), &files);
  for (const auto& [grasp, arms] : files) {
    for (const auto& [arm, name] : arms) {
      const std::filesystem::path path = dir / name;
      GeneralizedSuccessModel model = loadModel(path);
      if (model.grasp != grasp)
        throw ModelError(path.string(), "grasp",
                         "is '" + model.grasp + "' but " + file.string() + " lists this file for grasp '" + grasp + "'");
      if (model.arm != arm)
        throw ModelError(path.string(), "arm",
                         "is '" + std::string(toString(model.arm)) + "' but " + file.string() +
                             " lists this file for arm '" + std::string(toString(arm)) + "' of grasp '" + grasp + "'");
      catalog.models[grasp].emplace(arm, std::move(model));
    }
  }
  return catalog;
}

}  // namespace arplace::io
