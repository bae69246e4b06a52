#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace visual_collision_learning {

/// A small JSON value for metrics.json: objects keep insertion order, numbers are doubles (NaN and Inf
/// are written as null, which JSON can hold).
class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Json() = default;
  Json(double v) : type_(Type::kNumber), number_(v) {}  // NOLINT: implicit on purpose, for literals
  Json(int v) : type_(Type::kNumber), number_(v) {}      // NOLINT
  Json(bool v) : type_(Type::kBool), bool_(v) {}         // NOLINT
  Json(const char* v) : type_(Type::kString), string_(v) {}         // NOLINT
  Json(std::string v) : type_(Type::kString), string_(std::move(v)) {}  // NOLINT
  static Json object() { Json j; j.type_ = Type::kObject; return j; }
  static Json array() { Json j; j.type_ = Type::kArray; return j; }

  /// Object member, created (as null) on first use; keys keep their insertion order.
  Json& operator[](const std::string& key);
  void push_back(Json value);
  Type type() const { return type_; }

  std::string dump(int indent = 2) const;

 private:
  void dumpTo(std::string& out, int indent, int depth) const;
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace visual_collision_learning
