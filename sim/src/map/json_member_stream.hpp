#pragma once
//! \file json_member_stream.hpp
//! A SAX handler for nlohmann::json that reads a JSON object whose bulk is in a few arrays (a
//! node-link map's "nodes" and "links") without building the whole document: every other member
//! becomes a small json value in document(), and each element of a streamed array is built alone
//! and handed to a callback, then dropped. Peak memory is the largest element, not the file.
//! A document that is not an object is built whole (it is refused by the caller anyway).

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hazsim::detail {

class JsonMemberStream {
public:
  using json = nlohmann::json;
  //! Called with the array's key, the element's index and the element.
  using Element = std::function<void(const std::string& key, std::size_t index, json&& element)>;

  JsonMemberStream(std::vector<std::string> streamed, Element on_element)
      : streamed_(std::move(streamed)), on_element_(std::move(on_element)) {}

  //! The members read so far; a streamed array appears as an empty array once it has ended.
  const json& document() const { return document_; }
  //! A top-level key given twice (JSON leaves that undefined), or empty.
  const std::string& repeated_key() const { return repeated_; }

  // The nlohmann SAX interface.
  bool null() { return value(json(nullptr), false); }
  bool boolean(bool b) { return value(json(b), false); }
  bool number_integer(std::int64_t n) { return value(json(n), false); }
  bool number_unsigned(std::uint64_t n) { return value(json(n), false); }
  bool number_float(double x, const std::string&) { return value(json(x), false); }
  bool string(std::string& s) { return value(json(std::move(s)), false); }
  bool binary(json::binary_t& b) { return value(json::binary(std::move(b)), false); }
  bool start_object(std::size_t) { return value(json::object(), true); }
  bool start_array(std::size_t) { return value(json::array(), true); }
  bool end_object() { return end(); }
  bool end_array() { return end(); }
  bool key(std::string& k) {
    if (!stack_.empty()) {
      slot_ = &(*stack_.back())[k];
    } else if (member_level()) {
      if (document_.contains(k) && repeated_.empty()) {
        repeated_ = k;
      }
      key_ = std::move(k);
    }
    return true;
  }
  //! Syntax errors are thrown as nlohmann's own exceptions, as json::parse would.
  template <class Exception> bool parse_error(std::size_t, const std::string&, const Exception& error) {
    throw error;
  }

private:
  bool member_level() const { return object_ && !streaming_; }

  // A value starts (`opens`: an object or array whose content follows).
  bool value(json v, bool opens) {
    if (!started_) {
      started_ = true;
      if (opens && v.is_object()) {
        object_ = true;
        document_ = json::object();
        return true;
      }
    } else if (stack_.empty() && member_level() && opens && v.is_array() &&
               std::find(streamed_.begin(), streamed_.end(), key_) != streamed_.end()) {
      streaming_ = true;
      index_ = 0;
      return true;
    }
    json* at = place(std::move(v));
    if (opens) {
      stack_.push_back(at);
    } else if (stack_.empty()) {
      finish();
    }
    return true;
  }

  bool end() {
    if (!stack_.empty()) {
      stack_.pop_back();
      if (stack_.empty()) {
        finish();
      }
    } else if (streaming_) {
      streaming_ = false;
      document_[key_] = json::array();
    }
    return true; // else the end of the top-level object
  }

  json* place(json v) {
    if (stack_.empty()) {
      building_ = std::move(v);
      return &building_;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    *slot_ = std::move(v);
    return slot_;
  }

  // A value directly under the top level, or an element of a streamed array, is complete.
  void finish() {
    if (!object_) {
      document_ = std::move(building_);
    } else if (streaming_) {
      on_element_(key_, index_++, std::move(building_));
    } else {
      document_[key_] = std::move(building_);
    }
    building_ = json();
  }

  std::vector<std::string> streamed_;
  Element on_element_;
  json document_;
  json building_;
  std::vector<json*> stack_; // the containers of building_ still open
  json* slot_ = nullptr;     // where an object's next member goes
  std::string key_;          // the current top-level key
  std::string repeated_;
  std::size_t index_ = 0;
  bool started_ = false, object_ = false, streaming_ = false;
};

} // namespace hazsim::detail
