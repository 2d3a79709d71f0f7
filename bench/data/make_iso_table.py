#!/usr/bin/env python3
"""Writes bench/data/iso_ts_15066.json, faultbench's ISO/TS 15066 table, from
a reference compilation of the ISO/TS 15066 tables with source ids (the
first argument; the edition note of the output names what it was).

Same numbers as the reference; transient limits are the multiplier times the
quasi-static limit where the reference gives a multiplier (null otherwise);
the spring constant is converted from N/mm to N/m. Every area keeps its
source ids, and the file carries the reference's edition note and source
list. Run: python3 bench/data/make_iso_table.py [reference] [output]
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_REFERENCE = os.path.join(HERE, "..", "..", "..", "shared", "reference", "iso-ts-15066.json")
DEFAULT_OUTPUT = os.path.join(HERE, "iso_ts_15066.json")


def times(multiplier, value):
    return None if multiplier is None else multiplier * value


def main():
    reference = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_REFERENCE
    output = sys.argv[2] if len(sys.argv) > 2 else DEFAULT_OUTPUT
    with open(reference, encoding="utf-8") as f:
        ref = json.load(f)
    areas = []
    for r in ref["body_regions"]:
        areas.append({
            "area_number": r["area_number"],
            "region": r["region"],
            "area": r["area"],
            "body_side": r["body_side"],
            "quasi_static_force_n": r["quasi_static_force_N"],
            "quasi_static_pressure_n_per_cm2": r["quasi_static_pressure_N_per_cm2"],
            "transient_force_n": times(r["transient_force_multiplier"], r["quasi_static_force_N"]),
            "transient_pressure_n_per_cm2": times(r["transient_pressure_multiplier"],
                                                  r["quasi_static_pressure_N_per_cm2"]),
            "effective_spring_constant_n_per_m": r["effective_spring_constant_N_per_mm"] * 1000,
            "effective_mass_kg": r["effective_mass_kg"],
            "max_transfer_energy_j": r["max_transfer_energy_J"],
            "sources": r["sources"],
        })
    table = {
        "title": "faultbench ISO/TS 15066 body-model limits (Annex A, Tables A.2 and A.3)",
        "edition_note": ref["edition_note"],
        "compiled_from": "reference/iso-ts-15066.json: " + ref["title"],
        "generated_by": "bench/data/make_iso_table.py",
        "units": {
            "force": "N",
            "pressure": "N/cm^2",
            "spring_constant": "N/m",
            "mass": "kg",
            "energy": "J",
        },
        "conventions": [
            "transient_force_n = transient_force_multiplier x quasi_static_force_n and "
            "transient_pressure_n_per_cm2 = transient_pressure_multiplier x "
            "quasi_static_pressure_n_per_cm2 (multiplier 2, Table A.2 note c); null where the "
            "reference gives no transient value (skull/forehead, face).",
            "effective_spring_constant_n_per_m = the reference's N/mm value x 1000.",
            "max_transfer_energy_j is null where no source gives a number.",
            "sources: ids of the reference's source list (below) per quantity.",
        ],
        "sources": ref["sources"],
        "body_areas": areas,
    }
    with open(output, "w", encoding="utf-8") as f:
        json.dump(table, f, indent=1, ensure_ascii=False)
        f.write("\n")


if __name__ == "__main__":
    main()
