#include "sim/scene_compose.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "sim/mujoco_model.h"

namespace stylecost {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

std::string Where(const std::string& file, const XMLElement* e) {
  return e ? file + ":" + std::to_string(e->GetLineNum()) : file;
}

// Parses `text` (from `file`) into doc; throws InputError "FILE:LINE: not XML: ...".
void Parse(const std::string& file, const std::string& text, XMLDocument* doc) {
  if (doc->Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(file + ":" + std::to_string(doc->ErrorLineNum()) + ": not a valid XML file: " +
                     Excerpt(doc->ErrorStr() ? doc->ErrorStr() : "", 160));
  if (!doc->RootElement() || std::string(doc->RootElement()->Name()) != "mujoco")
    throw InputError(Where(file, doc->RootElement()) +
                     ": expected an MJCF model (a <mujoco> root element)");
}

// Replaces every <include file="..."/> below `e` by the children of the included file's root,
// file names relative to `dir` (MuJoCo resolves every include against the main file's folder).
void ExpandIncludes(XMLDocument* doc, XMLElement* e, const fs::path& dir, const std::string& file,
                    int depth) {
  if (depth > 16) throw InputError(Where(file, e) + ": includes nested more than 16 deep");
  for (XMLElement* c = e->FirstChildElement(); c;) {
    XMLElement* next = c->NextSiblingElement();
    if (std::string(c->Name()) == "include") {
      const char* f = c->Attribute("file");
      if (!f) throw InputError(Where(file, c) + ": include: expected a file attribute");
      const fs::path p = fs::path(f).is_absolute() ? fs::path(f) : dir / f;
      if (!IsRegularFile(p))
        throw InputError(Where(file, c) + ": include: file not found: " + p.string());
      XMLDocument inc;
      Parse(p.string(), ReadFile(p.string()), &inc);
      ExpandIncludes(&inc, inc.RootElement(), dir, p.string(), depth + 1);
      // Insert the included elements in order before the include element.
      XMLNode* after = c->PreviousSibling();
      for (const XMLElement* k = inc.RootElement()->FirstChildElement(); k;
           k = k->NextSiblingElement()) {
        XMLNode* copy = k->DeepClone(doc);
        after = after ? e->InsertAfterChild(after, copy) : e->InsertFirstChild(copy);
      }
      e->DeleteChild(c);
    } else {
      ExpandIncludes(doc, c, dir, file, depth);
    }
    c = next;
  }
}

// Makes the asset files of a model absolute (its compiler's meshdir, texturedir and assetdir,
// relative to `dir`), and removes those directories, so that the composed model finds them.
void AbsoluteAssets(XMLElement* root, const fs::path& dir) {
  std::string meshdir, texturedir, assetdir;
  for (XMLElement* c = root->FirstChildElement("compiler"); c;
       c = c->NextSiblingElement("compiler")) {
    if (const char* v = c->Attribute("meshdir")) meshdir = v;
    if (const char* v = c->Attribute("texturedir")) texturedir = v;
    if (const char* v = c->Attribute("assetdir")) assetdir = v;
    c->DeleteAttribute("meshdir");
    c->DeleteAttribute("texturedir");
    c->DeleteAttribute("assetdir");
  }
  for (XMLElement* a = root->FirstChildElement("asset"); a; a = a->NextSiblingElement("asset"))
    for (XMLElement* e = a->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string kind = e->Name();
      std::string sub = assetdir;
      if (kind == "mesh" && !meshdir.empty()) sub = meshdir;
      if (kind == "texture" && !texturedir.empty()) sub = texturedir;
      std::vector<std::pair<std::string, std::string>> set;
      for (const tinyxml2::XMLAttribute* at = e->FirstAttribute(); at; at = at->Next()) {
        const std::string n = at->Name();
        if (n.rfind("file", 0) != 0 || !*at->Value()) continue;
        fs::path p(at->Value());
        if (!p.is_absolute()) p = (fs::path(sub).is_absolute() ? fs::path(sub) : dir / sub) / p;
        set.emplace_back(n, p.lexically_normal().string());
      }
      for (const auto& [n, v] : set) e->SetAttribute(n.c_str(), v.c_str());
    }
}

XMLElement* FindNamed(XMLElement* e, const char* tag, const std::string& name) {
  for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == tag && c->Attribute("name") && name == c->Attribute("name"))
      return c;
    if (XMLElement* f = FindNamed(c, tag, name)) return f;
  }
  return nullptr;
}

// The parsed, expanded model of `file`.
void LoadModelDoc(const std::string& file, const std::string& text, XMLDocument* doc) {
  Parse(file, text, doc);
  const fs::path dir = fs::absolute(fs::path(file)).parent_path();
  ExpandIncludes(doc, doc->RootElement(), dir, file, 0);
  AbsoluteAssets(doc->RootElement(), dir);
}

std::string AngleUnit(XMLElement* root) {
  std::string angle;
  for (XMLElement* c = root->FirstChildElement("compiler"); c;
       c = c->NextSiblingElement("compiler"))
    if (const char* v = c->Attribute("angle")) angle = v;
  return angle;
}

std::string Vec(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os.precision(17);
  for (int i = 0; i < v.size(); ++i) os << (i ? " " : "") << v[i];
  return os.str();
}

const char* const kFrameAttributes[] = {"pos", "quat", "axisangle", "xyaxes", "zaxis", "euler"};

// Adds site `name` at frame f of the robot (below `robot`), unless f names that site already.
// Returns the element the frame is in (its body) and writes the frame attributes to *frame.
XMLElement* PlaceSite(XMLDocument* doc, XMLElement* robot, const RobotFrame& f,
                      const std::string& name, const RobotSpec& spec, XMLElement* frame) {
  XMLElement* existing = FindNamed(robot, "site", name);
  if (!f.site.empty()) {
    XMLElement* s = FindNamed(robot, "site", f.site);
    if (!s)
      throw InputError(spec.file + ": " + (name == "ee" ? "end_effector" : "base") +
                       ".site: the model " + spec.model + " has no site named '" + f.site + "'");
    if (existing && existing != s)
      throw InputError(spec.file + ": " + (name == "ee" ? "end_effector" : "base") +
                       ": the model " + spec.model + " has a site named '" + name +
                       "' that is not the one named here; rename it (stylecost reserves '" + name +
                       "')");
    for (const char* a : kFrameAttributes)
      if (const char* v = s->Attribute(a)) frame->SetAttribute(a, v);
    if (f.site != name) {
      XMLElement* copy = s->DeepClone(doc)->ToElement();
      copy->SetAttribute("name", name.c_str());
      s->Parent()->InsertAfterChild(s, copy);
    }
    return s->Parent()->ToElement();
  }
  XMLElement* b = FindNamed(robot, "body", f.body);
  if (!b)
    throw InputError(spec.file + ": " + (name == "ee" ? "end_effector" : "base") +
                     ".body: the model " + spec.model + " has no body named '" + f.body + "'");
  if (existing)
    throw InputError(spec.file + ": " + (name == "ee" ? "end_effector" : "base") + ": the model " +
                     spec.model + " has a site named '" + name +
                     "' already; name it (site: " + name + ") or rename it");
  XMLElement* s = doc->NewElement("site");
  s->SetAttribute("name", name.c_str());
  s->SetAttribute("pos", Vec(f.pos).c_str());
  s->SetAttribute("quat", Vec(f.quat).c_str());
  s->SetAttribute("size", "0.01");
  s->SetAttribute("rgba", "1 0.4 0 0");
  b->InsertFirstChild(s);
  frame->SetAttribute("pos", Vec(f.pos).c_str());
  frame->SetAttribute("quat", Vec(f.quat).c_str());
  return b;
}

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

}  // namespace

RobotModelText RobotModelXml(const RobotSpec& robot) {
  InstallMujocoHandlers();
  if (!IsRegularFile(robot.model))
    throw InputError(robot.file + ": model: file not found: " + robot.model);
  std::string ext = fs::path(robot.model).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // A URDF with a mesh folder: MuJoCo reads the folder from a <mujoco><compiler> element in
  // the URDF; a copy with it goes to a temporary file (nothing is written beside the user's).
  std::string load = robot.model, temp;
  if (ext == ".urdf" && !robot.meshdir.empty()) {
    std::string urdf = ReadFile(robot.model);
    const size_t at = urdf.find("<robot");
    const size_t end = at == std::string::npos ? at : urdf.find('>', at);
    if (end == std::string::npos) throw InputError(robot.model + ": no <robot> element");
    urdf.insert(end + 1, "<mujoco><compiler meshdir=\"" + robot.meshdir +
                             "/\" strippath=\"true\"/></mujoco>");
    char tmpl[] = "/tmp/stylecost-urdf-XXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for the URDF");
    close(fd);
    temp = load = tmpl;
    WriteFileAtomic(temp, urdf);
  }
  char err[1024] = "";
  std::unique_ptr<mjModel, MjModelDeleter> m;
  try {
    m.reset(mj_loadXML(load.c_str(), nullptr, err, sizeof err));
  } catch (const std::exception& e) {
    if (!temp.empty()) std::remove(temp.c_str());
    throw InputError(robot.model + ": " + e.what());
  }
  if (!temp.empty()) std::remove(temp.c_str());
  if (!m) throw InputError(robot.model + ": MuJoCo could not load the robot: " + err);
  RobotModelText out;
  for (int j = 0; j < m->njnt; ++j) out.joints.push_back(MjName(m.get(), mjOBJ_JOINT, j));
  out.motors = m->nu;
  std::string text;
  if (ext == ".urdf") {
    // MuJoCo's own conversion; the file is written beside nothing of the user's.
    char tmpl[] = "/tmp/stylecost-urdf-XXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for the URDF conversion");
    close(fd);
    const int ok = mj_saveLastXML(tmpl, m.get(), err, sizeof err);
    text = ok ? ReadFile(tmpl) : "";
    std::remove(tmpl);
    if (!ok) throw InputError(robot.model + ": MuJoCo could not convert the URDF: " + err);
  } else {
    text = ReadFile(robot.model);
  }
  XMLDocument doc;
  LoadModelDoc(robot.model, text, &doc);
  for (XMLElement* a = doc.RootElement()->FirstChildElement("asset"); a;
       a = a->NextSiblingElement("asset"))
    for (XMLElement* e = a->FirstChildElement(); e; e = e->NextSiblingElement())
      for (const tinyxml2::XMLAttribute* at = e->FirstAttribute(); at; at = at->Next())
        if (std::string(at->Name()).rfind("file", 0) == 0 && *at->Value())
          out.asset_files.push_back(at->Value());
  // Hinge joints only (a free joint would also stop the composition: it must be top level).
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] != mjJNT_HINGE) {
      static const char* const kinds[] = {"free", "ball", "slide", "hinge"};
      const std::string name = out.joints[j];
      XMLElement* e = nullptr;
      for (const char* tag : {"joint", "freejoint"})
        if (!e) e = FindNamed(doc.RootElement(), tag, name);
      throw InputError((ext == ".urdf" ? robot.model : Where(robot.model, e)) + ": joint " + name +
                       ": only hinge joints are supported (this one is " +
                       kinds[m->jnt_type[j] & 3] +
                       "); a free or ball joint, or a slide, is not "
                       "an arm joint stylecost can plan");
    }
  tinyxml2::XMLPrinter p;
  doc.Print(&p);
  out.xml = p.CStr();
  return out;
}

bool SceneTakesRobot(const std::string& scene_path) {
  if (!IsRegularFile(scene_path)) return false;
  XMLDocument doc;
  LoadModelDoc(scene_path, ReadFile(scene_path), &doc);
  return FindNamed(doc.RootElement(), "body", "robot_mount") != nullptr;
}

std::string ComposeScene(const std::string& scene_path, const RobotSpec& spec) {
  const RobotModelText robot_text = RobotModelXml(spec);
  XMLDocument robot;
  Parse(spec.model, robot_text.xml, &robot);
  XMLDocument scene;
  if (!IsRegularFile(scene_path)) throw InputError(scene_path + ": scene file not found");
  LoadModelDoc(scene_path, ReadFile(scene_path), &scene);
  XMLElement* mount_in_scene = FindNamed(scene.RootElement(), "body", "robot_mount");
  if (!mount_in_scene)
    throw InputError(scene_path +
                     ": the scene has no <body name=\"robot_mount\"> for a robot to stand on (a "
                     "scene without one holds its own arm)");
  const std::string robot_angle = AngleUnit(robot.RootElement());
  const std::string scene_angle = AngleUnit(scene.RootElement());
  if (!scene_angle.empty() && scene_angle != (robot_angle.empty() ? "degree" : robot_angle))
    throw InputError(scene_path + ": compiler angle=\"" + scene_angle + "\" differs from robot " +
                     spec.name + "'s (" + (robot_angle.empty() ? "degree" : robot_angle) +
                     "); the robot's unit holds for both: write the scene's angles as quat");

  XMLDocument out;
  XMLElement* root = out.NewElement("mujoco");
  out.InsertEndChild(root);
  const char* model_name = scene.RootElement()->Attribute("model");
  root->SetAttribute("model", model_name ? model_name : fs::path(scene_path).stem().c_str());
  std::vector<const XMLElement*> robot_bodies;
  for (const XMLElement* c = robot.RootElement()->FirstChildElement(); c;
       c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == "worldbody") {
      for (const XMLElement* b = c->FirstChildElement(); b; b = b->NextSiblingElement())
        robot_bodies.push_back(b);
      continue;
    }
    root->InsertEndChild(c->DeepClone(&out));
  }
  for (const XMLElement* c = scene.RootElement()->FirstChildElement(); c;
       c = c->NextSiblingElement())
    root->InsertEndChild(c->DeepClone(&out));
  XMLElement* mount = FindNamed(root, "body", "robot_mount");
  if (spec.mount_pos != Eigen::Vector3d::Zero() || spec.mount_quat != Eigen::Vector4d(1, 0, 0, 0)) {
    XMLElement* offset = out.NewElement("body");  // static: welded to the world
    offset->SetAttribute("name", "robot_mount_offset");
    offset->SetAttribute("pos", Vec(spec.mount_pos).c_str());
    offset->SetAttribute("quat", Vec(spec.mount_quat).c_str());
    mount->InsertEndChild(offset);
    mount = offset;
  }
  for (const XMLElement* b : robot_bodies) mount->InsertEndChild(b->DeepClone(&out));

  XMLElement* frame = out.NewElement("body");  // holds the end effector's frame attributes
  XMLElement* ee_body = nullptr;
  if (spec.ee.defined()) {
    ee_body = PlaceSite(&out, mount, spec.ee, "ee", spec, frame);
  } else if (XMLElement* s = FindNamed(mount, "site", "ee")) {
    ee_body = s->Parent()->ToElement();
    for (const char* a : kFrameAttributes)
      if (const char* v = s->Attribute(a)) frame->SetAttribute(a, v);
  } else {
    throw InputError(spec.file + ": end_effector: not given, and the model " + spec.model +
                     " has no site named 'ee' (name a site or a body and pose; its z axis is "
                     "where the hand points)");
  }
  if (spec.base.defined()) {
    XMLElement* unused = out.NewElement("body");
    PlaceSite(&out, mount, spec.base, "base", spec, unused);
    out.DeleteNode(unused);
  }
  if (XMLElement* payload = FindNamed(root, "body", "payload")) {
    XMLElement* moved = payload->DeepClone(&out)->ToElement();
    payload->Parent()->DeleteChild(payload);
    for (const char* a : kFrameAttributes) {
      moved->DeleteAttribute(a);
      if (const char* v = frame->Attribute(a)) moved->SetAttribute(a, v);
    }
    // The payload's mass is not simulated unless the scene gives it an <inertial> (MuJoCo would
    // otherwise take it from every geom's volume at density 1000, the visual ones included).
    if (!moved->FirstChildElement("inertial")) {
      XMLElement* in = out.NewElement("inertial");
      in->SetAttribute("pos", "0 0 0");
      in->SetAttribute("mass", "0");
      in->SetAttribute("diaginertia", "0 0 0");
      moved->InsertFirstChild(in);
    }
    ee_body->InsertEndChild(moved);
  }
  out.DeleteNode(frame);

  if (!spec.ignore.empty()) {
    XMLElement* contact = out.NewElement("contact");
    for (const auto& [b1, b2] : spec.ignore) {
      for (const std::string& b : {b1, b2})
        if (!FindNamed(mount, "body", b))
          throw InputError(spec.file + ": ignore_collisions: the model " + spec.model +
                           " has no body named '" + b + "'");
      XMLElement* x = out.NewElement("exclude");
      x->SetAttribute("body1", b1.c_str());
      x->SetAttribute("body2", b2.c_str());
      contact->InsertEndChild(x);
    }
    root->InsertEndChild(contact);
  }
  if (robot_text.motors == 0 && spec.torque_limits.size() > 0) {
    if (spec.torque_limits.size() != static_cast<int>(robot_text.joints.size()))
      throw InputError(spec.file + ": torque_limits: expected " +
                       std::to_string(robot_text.joints.size()) + " values (one per joint), got " +
                       std::to_string(spec.torque_limits.size()));
    XMLElement* act = out.NewElement("actuator");
    for (size_t j = 0; j < robot_text.joints.size(); ++j) {
      XMLElement* mo = out.NewElement("motor");
      mo->SetAttribute("name", ("motor_" + robot_text.joints[j]).c_str());
      mo->SetAttribute("joint", robot_text.joints[j].c_str());
      mo->SetAttribute("ctrllimited", "true");
      const double l = spec.torque_limits[static_cast<int>(j)];
      mo->SetAttribute("ctrlrange", (Vec(Eigen::Vector2d(-l, l))).c_str());
      act->InsertEndChild(mo);
    }
    root->InsertEndChild(act);
  }
  tinyxml2::XMLPrinter p;
  out.Print(&p);
  return p.CStr();
}

}  // namespace stylecost
