#!/usr/bin/env python3
"""Writes an ArduPilot DataFlash flight log with a known compass, for `benches/magfit.mjs`:
the same file for the lab's tab 6 (and `calib fit flight`) and for ArduPilot's MAGFit.

    python3 benches/gen_flight_dataflash.py OUT.bin MINUTES [MAG_HZ [ATT_HZ]]   # defaults 50, 25
    python3 benches/gen_flight_dataflash.py --check OUT.bin                     # pymavlink reads it

Deterministic: the same bytes on every run. Writes OUT.bin and OUT.json (the truth and the
ArduPilot parameters it implies).

The flight is gen_flight.py's (crates/imucal/tests/fixtures): turns, banks and climbs over
Trondheim on 2025-06-01, the field from pygeomag's WMM2025; the compass has offsets, soft iron
and an interference proportional to the battery current (TRUTH, gauss), 2 mG of noise per
axis, and is mounted as configured (COMPASS_ORIENT 0, internal), so that neither tool has an
orientation to fix and both do the same fits. The messages are those of ArduPilot 4.x, with
the FMTU that marks each instance column (`#`), which MAGFit needs to split messages by
instance:

  FMT, FMTU, PARM     COMPASS_OFS/DIA/ODI/SCALE/MOT*, ORIENT, EXTERNAL, USE, AHRS_EKF_TYPE 3
  MAG   (MAG_HZ)      TimeUS,I,MagX..Z,OfsX..Z,MOX..Z,Health,S: milligauss as int16, the field
                      as ArduPilot logs it, M_p (raw + OFS_p) with the parameters' M_p = I
  XKQ   (ATT_HZ)      TimeUS,C,Q1..Q4: EKF3 core 0's attitude, body → NED
  ATT   (ATT_HZ)      TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,AEKF (degrees)
  ORGN  (once, then every 10 s)  TimeUS,Type,Lat,Lng,Alt: the EKF origin MAGFit takes
  GPS   (5 Hz)        TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U
  BAT   (10 Hz)       TimeUS,Inst,Volt,VoltR,Curr,CurrTot (6–26 A)

MAGFit's example rate, a 10-minute flight of 30,000 compass samples, is MAG at 50 Hz; the
30-minute flight of the page's target is MAG at 100 Hz (180,000 samples).
"""

import json
import math
import os
import random
import sys

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "crates", "imucal", "tests", "fixtures")
sys.path.insert(0, FIXTURES)
# The DataFlash writer, the flight (its place, attitude, current and field) and the maths.
from gen_dataflash import Log  # noqa: E402
from gen_flight import PLACE, current, field_ned, inverse3, quat_from_euler, rotate_inverse  # noqa: E402

UNIX_START_S = 1_748_779_200  # 2025-06-01 12:00:00 UTC
GPS_EPOCH_UNIX_S, LEAP_S = 315_964_800, 18
TRUTH = {
    "mounting": 0,
    "b": [0.06, -0.04, 0.09],  # gauss, m = M⁻¹ e − b + c u
    "M": [[1.04, 0.02, -0.015], [0.02, 0.97, 0.01], [-0.015, 0.01, 1.01]],
    "c": [1.5e-3, -0.8e-3, 2.5e-3],  # gauss per ampere
    "noise_gauss": 0.002,
}
OFS_P = (20.0, -15.0, 10.0)  # the log's COMPASS_OFS (milligauss), undone by both tools
PARAMS = {
    "COMPASS_OFS_X": OFS_P[0], "COMPASS_OFS_Y": OFS_P[1], "COMPASS_OFS_Z": OFS_P[2],
    "COMPASS_DIA_X": 1.0, "COMPASS_DIA_Y": 1.0, "COMPASS_DIA_Z": 1.0,
    "COMPASS_ODI_X": 0.0, "COMPASS_ODI_Y": 0.0, "COMPASS_ODI_Z": 0.0,
    "COMPASS_SCALE": 1.0, "COMPASS_MOT_X": 0.0, "COMPASS_MOT_Y": 0.0, "COMPASS_MOT_Z": 0.0,
    "COMPASS_MOTCT": 0, "COMPASS_ORIENT": 0, "COMPASS_EXTERNAL": 0, "COMPASS_USE": 1,
    "COMPASS_DEV_ID": 97539, "COMPASS_ENABLE": 1, "AHRS_EKF_TYPE": 3, "EK3_PRIMARY": 0,
    "AHRS_ORIENTATION": 0,
}

# (type id, name, format, columns, FMTU units, FMTU multipliers)
FORMATS = [
    (172, "FMTU", "QBNN", "TimeUS,FmtType,UnitIds,MultIds", "s---", "F---"),
    (64, "PARM", "QNff", "TimeUS,Name,Value,Default", "s---", "F---"),
    (66, "MAG", "QBhhhhhhhhhBI", "TimeUS,I,MagX,MagY,MagZ,OfsX,OfsY,OfsZ,MOX,MOY,MOZ,Health,S",
     "s#GGGGGGGGG-s", "F-CCCCCCCCC-F"),
    (67, "XKQ", "QBffff", "TimeUS,C,Q1,Q2,Q3,Q4", "s#????", "F-????"),
    (68, "ATT", "QffffffB", "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,AEKF", "sdddddd-", "F000000-"),
    (69, "ORGN", "QBLLe", "TimeUS,Type,Lat,Lng,Alt", "s#DUm", "F-GGB"),
    (70, "GPS", "QBBIHBcLLeffffB", "TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U",
     "s#-s-S-DUmnhnh-", "F--C--BGGB000--"),
    (71, "BAT", "QBffff", "TimeUS,Inst,Volt,VoltR,Curr,CurrTot", "s#vvAa", "F-000?"),
]


def euler(t):
    return 0.8 * math.sin(0.31 * t), 0.5 * math.cos(0.17 * t), 0.4 * t


def flight(seconds, mag_hz, att_hz):
    rng = random.Random(20)
    ned = field_ned()
    log = Log()
    for type_id, name, form, labels, _, _ in FORMATS:
        log.fmt(type_id, name, form, labels)
    for type_id, name, form, labels, units, mults in FORMATS:
        assert len(units) == len(form) == len(mults), name
        log.msg("FMTU", 0, type_id, units, mults)
    for name, value in PARAMS.items():
        log.msg("PARM", 1000, name, float(value), float(value))
    inv_m = inverse3(TRUTH["M"])
    t0 = 1_000_000
    events = []
    for k in range(int(seconds * att_hz) + 1):
        events.append((t0 + k * 1_000_000 // att_hz, 1))
    for k in range(int(seconds * mag_hz)):
        events.append((t0 + 7_000 + k * 1_000_000 // mag_hz, 0))
    for k in range(int(seconds * 5) + 1):
        events.append((t0 + k * 200_000, 2))
    for k in range(int(seconds * 10) + 1):
        events.append((t0 + 3_000 + k * 100_000, 3))
    for k in range(int(seconds / 10) + 1):
        events.append((t0 + 1_000 + k * 10_000_000, 4))
    events.sort()
    lat, lng, alt = round(PLACE[0] * 1e7), round(PLACE[1] * 1e7), PLACE[2]
    for t, kind in events:
        s = (t - t0) / 1e6
        if kind == 1:
            roll, pitch, yaw = euler(s)
            q = quat_from_euler(roll, pitch, yaw)
            log.msg("XKQ", t, 0, *q)
            d = [math.degrees(a) for a in (roll, pitch, yaw % (2 * math.pi))]
            log.msg("ATT", t, d[0], d[0], d[1], d[1], d[2], d[2], 3)
        elif kind == 0:
            e = rotate_inverse(quat_from_euler(*euler(s)), ned)
            m = [sum(inv_m[i][j] * e[j] for j in range(3)) - TRUTH["b"][i] + TRUTH["c"][i] * current(s)
                 + rng.gauss(0, TRUTH["noise_gauss"]) for i in range(3)]
            logged = [int(round(1000 * m[i] + OFS_P[i])) for i in range(3)]
            log.msg("MAG", t, 0, *logged, *[int(o) for o in OFS_P], 0, 0, 0, 1, t)
        elif kind == 2:
            gps_s = UNIX_START_S + (t - t0) / 1e6 - GPS_EPOCH_UNIX_S + LEAP_S
            week = int(gps_s // 604_800)
            gms = int(round((gps_s - week * 604_800) * 1000))
            log.msg("GPS", t, 0, 3, gms, week, 14, 80, lat, lng, round(alt * 100), 0.0, 0.0, 0.0, 0.0, 1)
        elif kind == 3:
            u = current(s)
            log.msg("BAT", t, 0, 22.2, 22.4, u, 0.0)
        else:
            log.msg("ORGN", t, 0, lat, lng, round(alt * 100))
    return bytes(log.out)


def truth_params():
    """The ArduPilot parameters the truth implies: field = M (raw + OFS) + MOT · current,
    with e = M (m + b − c u), so OFS = 1000 b, DIA/ODI from M, MOT = −1000 M c."""
    m, b, c = TRUTH["M"], TRUTH["b"], TRUTH["c"]
    mc = [sum(m[i][j] * c[j] for j in range(3)) for i in range(3)]
    p = {}
    for i, a in enumerate("XYZ"):
        p[f"COMPASS_OFS_{a}"] = 1000 * b[i]
        p[f"COMPASS_DIA_{a}"] = m[i][i]
        p[f"COMPASS_MOT_{a}"] = -1000 * mc[i]
    p["COMPASS_ODI_X"], p["COMPASS_ODI_Y"], p["COMPASS_ODI_Z"] = m[0][1], m[0][2], m[1][2]
    return p


def check(path):
    from pymavlink import DFReader
    r = DFReader.DFReader_binary(path, zero_time_base=True)
    counts = {}
    first = {}
    while True:
        msg = r.recv_msg()
        if msg is None:
            break
        t = msg.get_type()
        counts[t] = counts.get(t, 0) + 1
        first.setdefault(t, msg.to_dict())
    print(json.dumps({"counts": counts, "first": {k: first[k] for k in ("MAG", "XKQ", "GPS", "ORGN", "BAT")}}, default=str))


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--check":
        check(sys.argv[2])
        return
    if len(sys.argv) not in (3, 4, 5):
        sys.exit(__doc__)
    out, minutes = sys.argv[1], float(sys.argv[2])
    mag_hz = int(sys.argv[3]) if len(sys.argv) > 3 else 50
    att_hz = int(sys.argv[4]) if len(sys.argv) > 4 else 25
    data = flight(minutes * 60, mag_hz, att_hz)
    with open(out, "wb") as f:
        f.write(data)
    stem = out[:-4] if out.endswith(".bin") else out
    with open(stem + ".json", "w") as f:
        json.dump({"truth": TRUTH, "ardupilot_params": truth_params(), "place": PLACE, "date": [2025, 6, 1],
                   "minutes": minutes, "mag_hz": mag_hz, "att_hz": att_hz,
                   "mag_samples": int(minutes * 60 * mag_hz), "bytes": len(data)}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
