#pragma once
// A JSON value for the validation report: objects (keys in insertion order), arrays, numbers,
// strings, booleans, null. apps/json_writer.h writes flat summaries; the report needs arrays of
// objects. Same conventions: non-finite numbers become null, numbers are written in their
// shortest round-trip form.
#include <string>
#include <utility>
#include <vector>

namespace tuberflow::validate
{
class Json
{
public:
  enum class Type
  {
    null,
    boolean,
    number,
    string,
    array,
    object
  };

  Json() = default;
  Json(double v) : type_(Type::number), number_(v) {}
  Json(int v) : Json(static_cast<double>(v)) {}
  Json(long v) : Json(static_cast<double>(v)) {}
  Json(long long v) : Json(static_cast<double>(v)) {}
  Json(unsigned v) : Json(static_cast<double>(v)) {}
  Json(unsigned long v) : Json(static_cast<double>(v)) {}
  Json(unsigned long long v) : Json(static_cast<double>(v)) {}
  Json(bool v) : type_(Type::boolean), bool_(v) {}
  Json(const char* s) : type_(Type::string), string_(s) {}
  Json(std::string s) : type_(Type::string), string_(std::move(s)) {}
  Json(const std::vector<double>& v) : type_(Type::array)
  {
    for (double x : v)
      items_.emplace_back(std::string(), Json(x));
  }
  Json(const std::vector<std::string>& v) : type_(Type::array)
  {
    for (const auto& x : v)
      items_.emplace_back(std::string(), Json(x));
  }

  static Json array()
  {
    Json j;
    j.type_ = Type::array;
    return j;
  }
  static Json object()
  {
    Json j;
    j.type_ = Type::object;
    return j;
  }

  /// Appends to an array.
  Json& push(Json v)
  {
    items_.emplace_back(std::string(), std::move(v));
    return *this;
  }
  /// Adds a key to an object.
  Json& set(const std::string& key, Json v)
  {
    items_.emplace_back(key, std::move(v));
    return *this;
  }
  std::size_t size() const { return items_.size(); }

  /// Text with two-space indentation; arrays of numbers stay on one line.
  std::string dump(int indent = 0) const;

private:
  Type type_ = Type::null;
  double number_ = 0;
  bool bool_ = false;
  std::string string_;
  std::vector<std::pair<std::string, Json>> items_;
};
} // namespace tuberflow::validate
