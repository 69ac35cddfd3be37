"""The 633 chute's curved inserts: their dimension rows for the tables chute_633.py writes
(each seed-derived with its line or assumed with the reason)."""


def _mm(point) -> str:
    return f"({point[0]:.0f}, {point[1]:.0f})"


def insert_dimensions(profiles: dict, option: int, half_width: float, design: dict) -> list:
    """The dimension rows of insert option 1 or 2 (tools/cad/chute_633.py's ``insert_profiles``
    result, the hood's half width [mm] and the insert's design keys)."""
    m = profiles[option].marks
    rows = [
        (
            "insert designed from",
            "meshes/chute_633/stream_as_built.json",
            "-",
            "seed 3389, 3456: the stream's trajectory mapped and the insert shaped around it "
            "(here the stream measured in a run of chute_633.yaml)",
        ),
        (
            "insert width",
            2 * half_width,
            "mm",
            "assumed: wall to wall, hung from the cover at its leading edge (seed 3454: easy to "
            "fit and remove; no pocket behind it open to the flow)",
        ),
        (
            "leading edge",
            _mm(1e3 * m["leading_edge"]),
            "mm (x, z)",
            f"assumed: {1e3 * m['lead_offset']:.0f} mm outside the stream's centreline, "
            f"{design['clearance'] * 1e3:.0f} mm beyond its 95 % edge (more than a lump's radius,"
            f" seed 3419)",
        ),
        (
            "meeting point",
            _mm(1e3 * m["meeting"]),
            "mm (x, z)",
            f"assumed: where the insert meets the centreline, {m['meeting_s']:.2f} m along the "
            f"stream from the pulley's top",
        ),
        (
            "turn radius",
            1e3 * m["turn_radius"],
            "mm",
            f"assumed: tighter than the stream's own ({1e3 * profiles['stream_radius']:.0f} mm"
            f" there), so the stream is pressed on and turned",
        ),
    ]
    if option == 1:
        rows += [
            (
                "approach",
                f"half-cosine offset, at most {design['approach_deg']:.0f}",
                "deg",
                "assumed: the stream's outer layer taken first at a grazing angle, the centreline"
                " met tangentially",
            ),
            (
                "high-angled flat plate",
                f"{-m['plate_deg']:.0f} (from the end of the turn)",
                "deg below +x",
                "seed 3391: a high angled flat plate draws the flow across to the top of the "
                "bottom section; the angle is assumed",
            ),
            (
                "bottom curve radius",
                1e3 * m["bottom_radius"],
                "mm",
                "seed 3393, 3462: a smooth curved plate introduces the flow onto the original "
                "floor's gradient; the radius is assumed",
            ),
            (
                "landing on the floor",
                _mm(1e3 * m["landing"]),
                "mm (x, z)",
                "assumed: follows from the radius (tangent to the floor)",
            ),
        ]
    else:
        rows += [
            (
                "lead-in plate",
                "flat, along the stream's tangent at the meeting point",
                "-",
                "seed 3476-3490: option 2 removes option 1's unique curvature for easier "
                "manufacture; a flat plate meeting the stream tangentially is assumed",
            ),
            (
                "rolled plate",
                "one radius (above)",
                "-",
                "seed 3481, 3488: simpler shapes; the single radius is assumed",
            ),
            (
                "flat plate onto the floor",
                f"{-m['plate_deg']:.0f}, a {m['kink_deg']:.0f} deg kink at the floor",
                "deg below +x",
                "seed 3481: no large bottom section; the plate's angle is assumed",
            ),
            (
                "landing on the floor",
                _mm(1e3 * m["landing"]),
                "mm (x, z)",
                "assumed: where the flat plate reaches the floor",
            ),
        ]
    return rows
