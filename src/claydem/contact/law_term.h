// claydem::contact law terms -- what an opt-in term of a pair law declares about itself.
//
// A pair law is the paper's linear contact with its bond (linear_law.h) plus opt-in
// terms, each a small value type in contact/terms/ listed once in laws.h. A term is its
// parameters (the fields of its struct) and declares:
//   kName           what it is, in words ("flat joint");
//   params()        its [[pair]] keys (TermParam below), the first the term's switch: the
//                   other keys are read only while active() (else "only with kOnText");
//   active()        whether it acts (a law none of whose terms is active runs the paper's
//                   kernels alone);
//   kNeedsBond      whether it needs a bond_rule to act ("... needs a bond_rule");
//   kOnText         how a user switches it on ("bond_model = \"flat_joint\"");
//   state()         its checkpoint layout (TermField: every field, parameters and derived
//                   values, written as a double each in this order), and valid(), the check
//                   of a state read back;
// and, where it has one, its share of the force pass (scalar and lane kernels), its
// energy, its rotational stiffness for the stable timestep and its calibration hint.
// The key table, the scenario reader, the calibration's setters and the calibrated.toml
// writer all read these declarations (io/keys.cpp, io/scenario_reader.cpp,
// calibrate/run_calibration.cpp): a key is declared here once.
// Mixing: a term is given per material pair ([[pair]]), never mixed from two materials;
// a pair without a [[pair]] table has every term off.
#pragma once
#include <span>
#include <string_view>

#include "claydem/core/key_decl.h"

namespace claydem::contact {

using core::KeyDecl;
using core::ParamKind;

// One key of a term (core/key_decl.h): its name in a [[pair]] table, its type and
// allowed range, its default while the term is active, its line in the scenario
// reference, and how it is read from and written to the term.
template <class Term>
using TermParam = KeyDecl<Term>;

// One field of a term's checkpoint state.
template <class Term>
struct TermField {
  std::string_view name;
  double (*get)(const Term&);
  void (*set)(Term&, double);
};

// A term whose being active makes a calibration steer a target by another parameter:
// with the term on, `target` is taken as proportional to `parameter` (when that is free
// and steers nothing else yet).
struct SteeredTarget {
  std::string_view target, parameter;
};

}  // namespace claydem::contact
