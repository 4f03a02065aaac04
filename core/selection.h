// Declarative point selection: comparison rules over feature columns, combined with all/any/not.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/features.h"

namespace mstamp::core {

/// A comparison of one feature against constants.
enum class CompareOp { Lt, Le, Gt, Ge, Eq, Ne, In };

/// One node of a selection rule: a comparison leaf or a combination of child rules.
/// `where` locates the node in its source so later checks report at the right place: for a
/// comparison parsed from JSON, its feature key ("scene.json:/layers/0/select/all/1/feature");
/// for the compact form, the term ("--select 'P.y>0.4'"); for combinations, the node itself.
struct Rule {
    enum class Kind { Compare, All, Any, Not };
    Kind kind = Kind::All;
    std::string where;

    // Compare: `feature OP value` or, for In, low <= feature <= high.
    std::string feature;
    CompareOp op = CompareOp::Gt;
    double value = 0.0;
    double high = 0.0;

    std::vector<Rule> children;  ///< All/Any: any number; Not: exactly one
};

/// Parses a rule written as JSON, the form scene files use:
/// `{"feature": "P.y", "gt": 0.4}` (ops lt le gt ge eq ne; several ops in one object must all
/// hold), `{"feature": "P.y", "in": [0.1, 0.4]}` (inclusive), `{"all": [...]}`,
/// `{"any": [...]}`, `{"not": {...}}`. `file` and `base_pointer` (the JSON pointer of the rule
/// inside that file, e.g. "/layers/0/select") locate errors: an unknown key or op, a wrong
/// type or an empty feature name throws mstamp::Error at "file:pointer/of/the/key".
Rule parse_rule_json(const std::string& json_text, const std::string& file,
                     const std::string& base_pointer = "");

/// Parses the command-line form of `mstamp cluster --select RULE`: either a JSON rule (text
/// starting with '{'), or comma-separated terms that must all hold, each term being
/// alternatives separated by '|' of which one must hold, each alternative `[!]FEATURE OP NUMBER`
/// (OP one of < <= > >= == = !=) or `[!]FEATURE in A..B`. Example: `P.y>0.4,speed<=2|age<3`.
/// Errors are located at `where` (e.g. "--select").
Rule parse_rule(const std::string& text, const std::string& where = "--select");

/// The features a rule reads, each once, in order of first use: what to ask a FeatureExtractor.
std::vector<std::string> rule_features(const Rule& rule);

/// Throws mstamp::Error at the leaf's location, "…/feature: unknown feature 'P.w'", for the
/// first comparison naming a feature not in `available`.
void check_rule_features(const Rule& rule, const std::vector<std::string>& available);

/// The mask of points the rule selects (1 selected, 0 not), one entry per point of the table.
/// Comparisons with NaN are false (so `ne` is true). Throws mstamp::Error at the leaf's
/// location when a feature the rule reads is not a column of the table.
std::vector<uint8_t> evaluate_rule(const Rule& rule, const FeatureTable& table);

/// Turns per-point scores (e.g. from a score script) into a selection: score >= threshold.
/// NaN scores are not selected.
std::vector<uint8_t> select_by_score(const std::vector<float>& scores, double threshold);

/// How many points a mask selects.
size_t selected_count(const std::vector<uint8_t>& mask);

}  // namespace mstamp::core
