#pragma once
// The options of `smooth`, once: for each its name, command-line spelling, help, domain, the
// method it belongs to and where it lives in a SmoothRequest. Both front ends are built from
// this table: the CLI adds one command-line option per row, Python accepts one keyword per row
// and documents it from the row. make_smooth_request turns the options a user gave (and a
// preset) into a checked SmoothRequest; the front ends only read their own syntax (a string
// on the command line, a Python object) into an OptionValue.
//
// Adding an option: a field in the options struct, a row in smooth_options()
// (src/solve/request_options.cpp). Nothing else.

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "mrfmesh/request.h"

namespace mrfmesh {

/// One option's value as a front end read it: nothing (an optional option left unset), a flag,
/// an integer, an unsigned integer (seeds), a number, a name or a list of vertices.
using OptionValue = std::variant<std::monostate, bool, long long, std::uint64_t, double, std::string, std::vector<int>>;

enum class OptionKind {
  Flag,            ///< bool
  Integer,         ///< long long within [lo, hi]
  Seed,            ///< any 64-bit unsigned integer
  Number,          ///< a finite double within the domain
  OptionalNumber,  ///< nothing, or a Number
  Name,            ///< one of `choices`
  VertexList,      ///< vertex indices (checked against the mesh when the request runs)
};

/// Which method an option belongs to: giving it to another method is an error.
enum class OptionGroup {
  Common,       ///< every method
  NormalField,  ///< auto and normal-field
  Metropolis,   ///< metropolis
  Edges,        ///< metropolis with an edge process (edges != none)
};

struct SmoothOption {
  std::string name;  ///< the Python keyword: sigma_n, lambda_, early_stop
  std::string flag;  ///< the command line's spelling: --sigma-n, --lambda, --no-early-stop
  OptionKind kind = OptionKind::Flag;
  OptionGroup group = OptionGroup::Common;
  std::string help;  ///< what it does, without its method and default (the front ends add them)
  /// Integer, Number, OptionalNumber: the domain [lo, hi], each end excluded when *_open.
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;  ///< Name: the accepted names
  std::string excludes;              ///< an option that cannot be given with this one set
  bool flag_negates = false;         ///< Flag: the command-line flag gives false (--no-early-stop)
  std::function<OptionValue(const SmoothRequest&)> get;              ///< the value in a request
  std::function<void(SmoothRequest&, const OptionValue&)> set;      ///< stores a checked value
};

/// Every option of `smooth` except `method` and `preset`, in the order the help lists them.
const std::vector<SmoothOption>& smooth_options();

/// The row named `name` (Python keyword), or nullptr.
const SmoothOption* find_smooth_option(const std::string& name);

/// The method(s) a group belongs to, as the messages and help texts name them: "" (Common),
/// "auto or normal-field", "metropolis", "metropolis with an edge process".
const char* option_group_methods(OptionGroup group);

/// An option as a user gave it: its name (Python keyword) and value.
struct GivenOption {
  std::string name;
  OptionValue value;
};

/// How a front end spells things in its messages.
struct RequestSyntax {
  std::function<std::string(const SmoothOption&)> option;    ///< "--sigma-n" / "sigma_n"
  std::function<std::string(const std::string&)> method;     ///< "--method metropolis" / "method='metropolis'"
  std::string give_edges;                                    ///< "give --edges METHOD" / "give edges=METHOD"
};

/// \brief The checked request for `method` (empty: auto) with `preset` (empty: none) and the
/// options the user gave. A preset implies metropolis and fills every option not given
/// (preset_settings, presets.h); the given options are stored in the table's order. Throws
/// UsageError, worded in `syntax`, for an unknown method, preset or option, a value of the
/// wrong kind or outside its domain, an option of another method (reported before an edge
/// option given without an edge process) and two options that exclude each other.
SmoothRequest make_smooth_request(const std::string& method, const std::string& preset,
                                  const std::vector<GivenOption>& given, const RequestSyntax& syntax);

/// Whether the request's method labels edges (auto, normal-field, metropolis with edges).
bool has_edge_process(const SmoothRequest& request);

/// A value as help texts show it: 0.5, 100, true, curvature, none (nothing or an empty list).
std::string option_value_text(const OptionValue& value);

/// An option's domain as messages state it: "> 0 and <= 1", ">= 0", "" when unbounded.
std::string option_domain_text(const SmoothOption& option);

}  // namespace mrfmesh
