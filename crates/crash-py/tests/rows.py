"""NHTSA-style damage-only rows (NASS protocol: 2, 4 or 6 crush points) in
the batch columns, deterministic for a seed; shared by the tests and
scripts/bench-python-batch.py."""

import numpy as np

FACES = np.array(["front", "rear", "left", "right"], dtype=object)
NHTSA = np.array(["honda civic 2003", "ford taurus 2000", "chevrolet malibu 2004"], dtype=object)


def damage_only(rows: int, seed: int = 42) -> dict:
    """A dict of numpy columns (floats with NaN blanks, object text with None)."""
    rng = np.random.default_rng(seed)
    out = {"case_id": np.array([f"R-{i}" for i in range(rows)], dtype=object)}
    for v in ("v1", "v2"):
        weight = rng.uniform(2000, 5200, rows).round()
        a = rng.uniform(36, 50, rows).round()
        b = rng.uniform(54, 70, rows).round()
        k = (np.sqrt(a * b) * rng.uniform(0.95, 1.15, rows)).round()
        overhang = rng.uniform(30, 40, rows).round()
        length = (a + b + overhang + rng.uniform(35, 55, rows)).round()
        width = rng.uniform(66, 78, rows).round()
        face = FACES[rng.integers(0, 4, rows)]
        side = (face == "left") | (face == "right")
        size = np.where(side, length, width)
        dwidth = (size * rng.uniform(0.4, 0.95, rows)).round()
        room = (size - dwidth) / 2
        offset = (rng.uniform(-1, 1, rows) * room * 0.9).round()
        points = rng.choice([2, 4, 6], rows)
        crush = rng.uniform(0, 6, (6, rows)).round(1) + rng.uniform(2, 14, rows).round(1)
        crush = np.where(side, np.minimum(crush, 0.35 * width), crush)
        for j in range(6):
            crush[j] = np.where(points > j, crush[j], np.nan)
        normal = np.select([face == "front", face == "rear", face == "left"], [0.0, 180.0, -90.0], 90.0)
        pdof = (normal + rng.uniform(-30, 30, rows)).round()
        form = rng.integers(0, 10, rows)  # 0-5: A/B, 6-8: class, 9: an NHTSA vehicle (front face)
        nhtsa = (form == 9) & (face == "front")
        klass = (form >= 6) & ~nhtsa
        ab = ~klass & ~nhtsa
        out.update(
            {
                f"{v}_weight_lb": weight,
                f"{v}_front_axle_in": a,
                f"{v}_rear_axle_in": b,
                f"{v}_yaw_radius_in": k,
                f"{v}_length_in": length,
                f"{v}_width_in": width,
                f"{v}_front_overhang_in": overhang,
                f"{v}_face": face.copy(),
                f"{v}_damage_width_in": dwidth,
                f"{v}_offset_in": offset,
                **{f"{v}_c{j + 1}_in": crush[j] for j in range(6)},
                f"{v}_pdof_deg": pdof,
                f"{v}_a_lb_in": np.where(ab, rng.uniform(150, 450, rows).round(1), np.nan),
                f"{v}_b_lb_in2": np.where(ab, rng.uniform(30, 120, rows).round(1), np.nan),
                f"{v}_class": np.where(klass, rng.integers(1, 6, rows).astype(str), None).astype(object),
                f"{v}_nhtsa_vehicle": np.where(nhtsa, NHTSA[rng.integers(0, len(NHTSA), rows)], None),
            }
        )
    out["mode"] = np.where(rng.integers(0, 8, rows) == 0, "crash3", None).astype(object)
    return out


def with_bad_rows(table: dict) -> dict:
    """The same rows, some of them broken (each breaks one rule)."""
    t = {k: v.copy() for k, v in table.items()}
    t["v1_damage_width_in"][3] = -72
    t["v2_c1_in"][8], t["v2_c2_in"][8], t["v2_c3_in"][8] = 10, np.nan, 12
    t["v1_face"][12] = "top"
    t["v1_c1_in"][15], t["v1_c2_in"][15], t["v1_c3_in"][15], t["v1_c4_in"][15] = 5, 6, 7, np.nan
    t["v2_weight_lb"][20] = np.inf
    t["v1_a_lb_in"][25], t["v1_b_lb_in2"][25], t["v1_class"][25] = np.nan, np.nan, np.nan
    t["v1_nhtsa_vehicle"][25] = "xyzzy plugh 1999"
    t["v1_face"][25] = "front"
    t["mode"][30] = "fast"
    return t


BAD_ROWS = [3, 8, 12, 15, 20, 25, 30]
