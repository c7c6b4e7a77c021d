"""The sigma bound both ways (printed eq. 20, derived) and its variants at the Sec. 4.1 values.

Run: python derivations/sigma_bounds.py
"""
from foanalysis.paper.derivation import derivation_result

if __name__ == "__main__":
    res = derivation_result()
    cases = [("printed_eq20", res["sigma_bound"]["printed_eq20"]), ("derived", res["sigma_bound"]["derived"])]
    cases += [(v["name"], v) for v in res["variants"]]
    print(f"{'case':<20} {'k_e=7200':>12} {'k_e=8000':>12} {'k_e=8800':>12}  0..0.05 inside  formula")
    for name, b in cases:
        v = b["values_by_k_e"]
        print(f"{name:<20} {v['7200']:>12.6g} {v['8000']:>12.6g} {v['8800']:>12.6g}  "
              f"{str(b['paper_range_inside']):<14}  {b['formula']}")
        if b.get("note"):
            print(f"{'':<20} note: {b['note']}")
