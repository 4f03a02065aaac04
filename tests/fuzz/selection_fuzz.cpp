// libFuzzer target: the selection-rule parsers (the command-line form `P.y>0.4,speed<=2|!age in
// 0..3` and the JSON form of scene files); a rule that parses is evaluated on a small table.
#include "core/features.h"
#include "core/selection.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mstamp;
    const std::string text = fuzz::bytes(data, size);
    for (const bool json : {false, true})
        fuzz::expect_loaded_or_error([&] {
            const core::Rule rule =
                json ? core::parse_rule_json(text, "fuzz.json", "/select") : core::parse_rule(text);
            // A table of three points holding every feature the rule reads.
            core::FeatureTable table;
            table.point_count = 3;
            for (const std::string& name : core::rule_features(rule)) {
                core::Attribute column;
                column.name = name;
                column.values = {-1.0f, 0.5f, 2.0f};
                table.columns.push_back(column);
            }
            const std::vector<uint8_t> mask = core::evaluate_rule(rule, table);
            MSTAMP_CHECK(mask.size() == 3);
        });
    return 0;
}
