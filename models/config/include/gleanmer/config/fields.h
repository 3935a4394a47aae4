#pragma once
// Self-describing config structs: a struct lists its fields once, each with its key (relative to
// the struct), the member it sets, unit, range or choices and a one-line description, as VCML's
// property<T> does for a module. The default of a field is the struct's member initialiser.
//
// From the descriptions of a root struct come, without a second list of keys:
//   - the parameter registry (specsOf: key, type, default, unit, range, description),
//   - the typed struct from a loaded Config (readFields),
// and so --print-config, the JSON config dump and the generated reference page.
//
//   const Fields<CacheConfig>& CacheConfig::fields() {
//     static const Fields<CacheConfig> f = {
//         number("line_bytes", &CacheConfig::line_bytes, "bytes", 4, 4096, "line size").pow2(),
//         flag("write_allocate", &CacheConfig::write_allocate, "a write miss fills the line")};
//     return f;
//   }
//   // A parent nests it under a prefix:  nest("cache.", &GmConfig::cache, CacheConfig::fields())
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "gleanmer/config/config.h"

namespace gleanmer::config {

template <class S>
struct Field {
  ParamSpec spec;  // key relative to S; default_value is filled from S's initialisers
  std::function<nlohmann::json(const S&)> get;
  std::function<void(S&, const nlohmann::json&)> set;  // the value already passed spec's checks

  Field pow2() && {  // an integer that must be a power of two
    spec.power_of_two = true;
    return std::move(*this);
  }
  // The plausible range of a structural parameter and why (ParamSpec::plausible_min).
  Field plausible(double lo, double hi, std::string reason) && {
    spec.plausible_min = lo;
    spec.plausible_max = hi;
    spec.plausible_reason = std::move(reason);
    return std::move(*this);
  }
};

template <class S>
using Fields = std::vector<Field<S>>;

namespace detail {

// A callable giving the member a field sets: a pointer to member or a lambda `T& (S&)`.
template <class S, class Access>
auto& member(const Access& access, S& s) {
  if constexpr (std::is_member_object_pointer_v<Access>) {
    return s.*access;
  } else {
    return access(s);
  }
}

template <class S, class Access>
using MemberType =
    std::remove_reference_t<decltype(member<S>(std::declval<Access>(), std::declval<S&>()))>;

template <class T>
T numberAs(const nlohmann::json& v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v.get<double>());
  } else if (v.is_number_unsigned()) {
    return static_cast<T>(v.get<std::uint64_t>());
  } else {
    return static_cast<T>(v.get<std::int64_t>());
  }
}

}  // namespace detail

// An integer or floating-point member, inclusive range [min, max].
template <class S, class Access>
Field<S> number(std::string key, Access access, std::string unit, double min, double max,
                std::string description) {
  using T = detail::MemberType<S, Access>;
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "number() of a number");
  Field<S> f;
  f.spec.key = std::move(key);
  f.spec.type = std::is_floating_point_v<T> ? ParamType::kFloat : ParamType::kInt;
  f.spec.unit = std::move(unit);
  f.spec.min = min;
  f.spec.max = max;
  f.spec.description = std::move(description);
  f.get = [access](const S& s) {
    return nlohmann::json(detail::member<S>(access, const_cast<S&>(s)));
  };
  f.set = [access](S& s, const nlohmann::json& v) {
    detail::member<S>(access, s) = detail::numberAs<T>(v);
  };
  return f;
}

template <class S, class Access>
Field<S> flag(std::string key, Access access, std::string description) {
  Field<S> f;
  f.spec.key = std::move(key);
  f.spec.type = ParamType::kBool;
  f.spec.description = std::move(description);
  f.get = [access](const S& s) {
    return nlohmann::json(static_cast<bool>(detail::member<S>(access, const_cast<S&>(s))));
  };
  f.set = [access](S& s, const nlohmann::json& v) { detail::member<S>(access, s) = v.get<bool>(); };
  return f;
}

// A member of type E (an enum, or a string) chosen by name; the names in the order listed are
// the accepted values.
template <class S, class Access, class E = detail::MemberType<S, Access>>
Field<S> choice(std::string key, Access access, std::vector<std::pair<std::string, E>> names,
                std::string description) {
  Field<S> f;
  f.spec.key = std::move(key);
  f.spec.type = ParamType::kString;
  for (const auto& [name, value] : names)
    f.spec.choices.push_back(name);
  f.spec.description = std::move(description);
  f.get = [access, names](const S& s) {
    const E& value = detail::member<S>(access, const_cast<S&>(s));
    for (const auto& [name, v] : names)
      if (v == value) return nlohmann::json(name);
    return nlohmann::json();  // not a listed value: the registry rejects it as a default
  };
  f.set = [access, names](S& s, const nlohmann::json& v) {
    for (const auto& [name, value] : names)
      if (name == v.get<std::string>()) detail::member<S>(access, s) = value;
  };
  return f;
}

// The member `inner` of the member `outer` of S, as an accessor for number/flag/choice/nest:
// at(&AcceleratorConfig::decoder, &DepthDecoderConfig::pixels_per_cycle).
template <class S, class M, class T>
auto at(M S::*outer, T M::*inner) {
  return [outer, inner](S& s) -> T& { return (s.*outer).*inner; };
}

// A field whose key does not map 1:1 onto one member (a unit conversion, an encoded value).
// `spec` gives key, type, unit, range and description; get and set convert.
template <class S>
Field<S> custom(ParamSpec spec, std::function<nlohmann::json(const S&)> get,
                std::function<void(S&, const nlohmann::json&)> set) {
  return Field<S>{std::move(spec), std::move(get), std::move(set)};
}

// The fields of a sub-struct (reached through `access`) under `prefix` (e.g. "cache.").
template <class S, class Access, class Sub = detail::MemberType<S, Access>>
Fields<S> nest(const std::string& prefix, Access access, const Fields<Sub>& sub) {
  Fields<S> out;
  for (const Field<Sub>& f : sub) {
    Field<S> g;
    g.spec = f.spec;
    g.spec.key = prefix + f.spec.key;
    g.get = [access, get = f.get](const S& s) {
      return get(detail::member<S>(access, const_cast<S&>(s)));
    };
    g.set = [access, set = f.set](S& s, const nlohmann::json& v) {
      set(detail::member<S>(access, s), v);
    };
    out.push_back(std::move(g));
  }
  return out;
}

// Concatenates field lists (a struct's own fields and its nested ones).
template <class S>
Fields<S> join(std::initializer_list<Fields<S>> parts) {
  Fields<S> out;
  for (const Fields<S>& p : parts)
    out.insert(out.end(), p.begin(), p.end());
  return out;
}

// The registry entries of `fields` under `prefix`, defaults taken from `defaults`.
template <class S>
std::vector<ParamSpec> specsOf(const Fields<S>& fields, const S& defaults = S{},
                               const std::string& prefix = "") {
  std::vector<ParamSpec> out;
  for (const Field<S>& f : fields) {
    ParamSpec spec = f.spec;
    spec.key = prefix + spec.key;
    spec.default_value = f.get(defaults);
    out.push_back(std::move(spec));
  }
  return out;
}

// Sets every field of `out` from the effective values of `config` (keys under `prefix`).
template <class S>
void readFields(const Config& config, const Fields<S>& fields, S& out,
                const std::string& prefix = "") {
  for (const Field<S>& f : fields)
    f.set(out, config.valueOf(prefix + f.spec.key));
}

}  // namespace gleanmer::config
