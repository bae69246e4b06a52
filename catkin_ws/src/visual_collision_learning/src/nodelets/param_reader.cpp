#include "param_reader.h"

#include <cmath>
#include <limits>

namespace visual_collision_learning {

ParamReader::ParamReader(const XmlRpc::XmlRpcValue& value, std::string name) : value_(value), name_(std::move(name)) {
  if (value_.getType() != XmlRpc::XmlRpcValue::TypeStruct) throw ParamError(name_ + ": must be a dictionary");
}

ParamReader ParamReader::fromNodeHandle(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(nh.getNamespace(), value) || value.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    value = XmlRpc::XmlRpcValue();
    value.begin();  // forces TypeStruct on an empty value
  }
  return ParamReader(value, nh.getNamespace());
}

bool ParamReader::has(const std::string& key) const {
  return const_cast<XmlRpc::XmlRpcValue&>(value_).hasMember(key);
}

double ParamReader::toDouble(const XmlRpc::XmlRpcValue& v, const std::string& name) {
  XmlRpc::XmlRpcValue& m = const_cast<XmlRpc::XmlRpcValue&>(v);
  if (m.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(m);
  if (m.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(m);
  // YAML's .nan/.inf reach the parameter server as strings in some loaders.
  if (m.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string s = static_cast<std::string>(m);
    if (s == ".nan" || s == "nan" || s == "NaN") return std::numeric_limits<double>::quiet_NaN();
    if (s == ".inf" || s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-.inf" || s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw ParamError(name + ": must be a number");
}

void ParamReader::get(const std::string& key, double& out) {
  read_.insert(key);
  if (!has(key)) return;
  out = toDouble(value_[key], fullName(key));
}

void ParamReader::get(const std::string& key, int& out) {
  read_.insert(key);
  if (!has(key)) return;
  if (value_[key].getType() != XmlRpc::XmlRpcValue::TypeInt) throw ParamError(fullName(key) + ": must be an integer");
  out = static_cast<int>(value_[key]);
}

void ParamReader::get(const std::string& key, std::uint32_t& out) {
  int v = static_cast<int>(out);
  get(key, v);
  if (v < 0) throw ParamError(fullName(key) + ": must be >= 0");
  out = static_cast<std::uint32_t>(v);
}

void ParamReader::get(const std::string& key, bool& out) {
  read_.insert(key);
  if (!has(key)) return;
  if (value_[key].getType() != XmlRpc::XmlRpcValue::TypeBoolean) throw ParamError(fullName(key) + ": must be true or false");
  out = static_cast<bool>(value_[key]);
}

void ParamReader::get(const std::string& key, std::string& out) {
  read_.insert(key);
  if (!has(key)) return;
  if (value_[key].getType() != XmlRpc::XmlRpcValue::TypeString) throw ParamError(fullName(key) + ": must be a string");
  out = static_cast<std::string>(value_[key]);
}

void ParamReader::get(const std::string& key, std::vector<double>& out) {
  read_.insert(key);
  if (!has(key)) return;
  XmlRpc::XmlRpcValue& v = value_[key];
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) throw ParamError(fullName(key) + ": must be a list of numbers");
  out.clear();
  for (int i = 0; i < v.size(); ++i) out.push_back(toDouble(v[i], fullName(key) + "[" + std::to_string(i) + "]"));
}

void ParamReader::get(const std::string& key, std::vector<std::string>& out) {
  read_.insert(key);
  if (!has(key)) return;
  XmlRpc::XmlRpcValue& v = value_[key];
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) throw ParamError(fullName(key) + ": must be a list of strings");
  out.clear();
  for (int i = 0; i < v.size(); ++i) {
    if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) {
      throw ParamError(fullName(key) + "[" + std::to_string(i) + "]: must be a string");
    }
    out.push_back(static_cast<std::string>(v[i]));
  }
}

void ParamReader::get(const std::string& key, std::array<double, 2>& out) {
  std::vector<double> v(out.begin(), out.end());
  get(key, v);
  if (v.size() != 2) throw ParamError(fullName(key) + ": must be a list of 2 numbers, got " + std::to_string(v.size()));
  out = {{v[0], v[1]}};
}

void ParamReader::get(const std::string& key, Eigen::Vector3d& out) {
  std::vector<double> v(out.data(), out.data() + 3);
  get(key, v);
  if (v.size() != 3) throw ParamError(fullName(key) + ": must be a list of 3 numbers, got " + std::to_string(v.size()));
  out = Eigen::Vector3d(v[0], v[1], v[2]);
}

ParamReader ParamReader::child(const std::string& key) {
  read_.insert(key);
  if (!has(key)) {
    XmlRpc::XmlRpcValue empty;
    empty.begin();
    return ParamReader(empty, fullName(key));
  }
  return ParamReader(value_[key], fullName(key));
}

std::vector<ParamReader> ParamReader::list(const std::string& key) {
  read_.insert(key);
  std::vector<ParamReader> out;
  if (!has(key)) return out;
  XmlRpc::XmlRpcValue& v = value_[key];
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) throw ParamError(fullName(key) + ": must be a list");
  for (int i = 0; i < v.size(); ++i) out.emplace_back(v[i], fullName(key) + "[" + std::to_string(i) + "]");
  return out;
}

void ParamReader::rejectUnknown() const {
  std::string unknown;
  for (auto it = const_cast<XmlRpc::XmlRpcValue&>(value_).begin(); it != const_cast<XmlRpc::XmlRpcValue&>(value_).end(); ++it) {
    if (!read_.count(it->first)) unknown += (unknown.empty() ? "" : ", ") + fullName(it->first);
  }
  if (!unknown.empty()) throw ParamError("unknown parameter(s): " + unknown);
}

}  // namespace visual_collision_learning
