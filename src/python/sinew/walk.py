"""The stepping cat's stride analysis (README "The stepping cat"; issue 21).

    python3 -m sinew.walk DIR [--figure OUT.png] [--limb LIMB.xml] [--standing-height M]

reads a run of ``sinew run limbs/cat_treadmill.xml --controller limbs/cat_stepping.xml`` from
DIR (kinematics.csv, contacts.csv, muscles.csv, afferents.csv; controller.csv if present),
prints its stride metrics and, with --figure, draws joint angles, the paw's vertical and
fore-aft ground reaction, MG's and SOL's fascicle against musculotendon length, and the ankle
extensors' Ia/II/Ib over the stride (needs matplotlib). Exit status 0 when the run walks
(README "The stepping cat", criterion 1), 1 when it does not or the figure cannot be drawn, 2
when DIR cannot be read. Importable: :func:`stride_metrics`, :func:`figure`,
:func:`rule_variant`. NumPy only otherwise.

Strides are cut where the paw takes load, as on a force plate: stance while its vertical
reaction (foot and digits) exceeds 0.05 of body weight, not at the controller's phase changes,
so that the metrics judge what the paw did (a toe brushing the belt in swing is not a stance).
"""
import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

BW = 3 * 9.8066                 # the 3 kg cat's weight [N] (limbs/cat_hindlimb_ground.xml)
# limbs/cat_treadmill.xml standing with the belt at 0 (limbs/cat_stand.csv and
# limbs/cat_stand_reflex.xml, 10 s; the mean of pelvis_y after 1 s): the height the walk's
# pelvis is judged from (within 1.5 cm)
STANDING_HEIGHT = 0.01781       # [m]
SETTLE = 2.0                    # strides before this are the start-up, not judged [s]
PAW_BODIES = ("foot", "digits")
STOP_MARGIN = math.radians(0.5)  # "on a stop": within 0.5 deg of its range end (1 mm for a slide)
STOP_MAX = 0.05                  # longest allowed rest on a stop [s]
LOAD_ON = 0.05 * BW              # stance: the paw's vertical reaction above this [N]
FLICKER = 0.02                   # gaps and touches shorter than this are one event [s]
EARLY = 0.2                      # early stance, the E2 yield: the first 0.2 of stance


def _table(path, want=None):
    """A CSV's columns by name (only want's, when given) as float arrays."""
    with open(path) as f:
        head = f.readline().strip().split(",")
    names = head if want is None else ["t"] + [c for c in want if c != "t"]
    missing = [c for c in names if c not in head]
    if missing:
        raise ValueError(f"{path}: no column {missing[0]}")
    a = np.loadtxt(path, delimiter=",", skiprows=1, usecols=[head.index(c) for c in names], ndmin=2)
    return {c: a[:, i] for i, c in enumerate(names)}


def _runs(mask):
    """(start, stop) index pairs of the True runs of a boolean array."""
    d = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return np.flatnonzero(d == 1), np.flatnonzero(d == -1)


def _debounce(on, n):
    """Contact with gaps and touches shorter than n samples removed (gaps filled first)."""
    on = on.copy()
    s, e = _runs(~on)
    for a, b in zip(s, e):
        if b - a < n and a > 0 and b < len(on):
            on[a:b] = True
    s, e = _runs(on)
    for a, b in zip(s, e):
        if b - a < n:
            on[a:b] = False
    return on


def _ranges(limb):
    """Joint names and ranges [rad or m] of the limb file (sinew.load resolves <limb base>)."""
    from . import load
    m = load(str(limb))
    return list(m.joint_names), np.asarray(m.joint_lo), np.asarray(m.joint_hi)


def _default_limb():
    here = os.path.dirname(os.path.abspath(__file__))
    for root in (os.getcwd(), os.path.join(here, "..", "..", "..")):
        p = os.path.join(root, "limbs", "cat_treadmill.xml")
        if os.path.isfile(p):
            return os.path.normpath(p)
    raise FileNotFoundError("limbs/cat_treadmill.xml not found: pass limb=")


def stride_metrics(dir, limb=None, standing_height=STANDING_HEIGHT, settle=SETTLE, ranges=None):
    """The walk's criteria (README "The stepping cat") from DIR's CSVs, as a dict.

    limb: the limb file the run used (default limbs/cat_treadmill.xml), for the joint ranges;
    or ranges=(names, lo, hi) directly. Lengths in m, times in s, forces in N unless named.
    """
    kin = _table(os.path.join(dir, "kinematics.csv"))
    t = kin["t"]
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1e-3
    con = _table(os.path.join(dir, "contacts.csv"), [f"{b}.grf_{a}" for b in PAW_BODIES for a in "xy"])
    mus = _table(os.path.join(dir, "muscles.csv"),
                 ["sol.force", "sol.force_norm", "mg.lce", "mg.lmt"])
    r = {"duration": float(t[-1]), "dt": dt}

    # 1. it walks: the pelvis near its standing height, no joint resting on a stop
    y = kin["pelvis_y.q"]
    late = t >= settle
    dev = y[late] - standing_height
    r["standing_height"] = standing_height
    r["pelvis_dev_min"], r["pelvis_dev_max"] = float(dev.min()), float(dev.max())
    r["pelvis_ok"] = bool(np.abs(dev).max() <= 0.015)
    names, lo, hi = ranges if ranges is not None else _ranges(limb or _default_limb())
    stops = {}
    for j, n in enumerate(names):
        q = kin[f"{n}.q"]
        margin = STOP_MARGIN if not n.startswith("pelvis") else 1e-3
        s, e = _runs((q <= lo[j] + margin) | (q >= hi[j] - margin))
        stops[n] = float((e - s).max() * dt) if len(s) else 0.0
    r["stop_longest"] = stops
    r["stops_ok"] = bool(max(stops.values()) <= STOP_MAX)

    # strides: touchdown to touchdown of the loaded paw, flicker removed
    fy = con["foot.grf_y"] + con["digits.grf_y"]
    fx = con["foot.grf_x"] + con["digits.grf_x"]
    on = _debounce(fy > LOAD_ON, max(1, int(round(FLICKER / dt))))
    s, e = _runs(on)
    keep = t[np.minimum(s, len(t) - 1)] >= settle
    s, e = s[keep], e[keep]
    # a stride: a stance [s_i, e_i) and the swing to s_{i+1}
    n = len(s) - 1
    r["strides"] = max(n, 0)
    f0 = float(np.median(mus["sol.force"] / np.where(mus["sol.force_norm"] > 0, mus["sol.force_norm"], np.nan)))
    r["sol_f0"] = f0
    cyc, st, sw, peak, brake, prop, solpk, yield_ = [], [], [], [], [], [], [], []
    for i in range(n):
        a, b, c = s[i], e[i], s[i + 1]
        cyc.append((c - a) * dt)
        st.append((b - a) * dt)
        sw.append((c - b) * dt)
        peak.append(fy[a:b].max() / BW)
        k = max(1, int(round(0.3 * (b - a))))
        brake.append(float(fx[a:a + k].mean()))
        prop.append(float(fx[b - k:b].mean()))
        solpk.append(mus["sol.force"][a:b].max() / f0)
        k = max(1, int(round(EARLY * (b - a))))
        yield_.append((mus["mg.lce"][a + k] - mus["mg.lce"][a], mus["mg.lmt"][a + k] - mus["mg.lmt"][a]))
    cyc, st, sw = np.array(cyc), np.array(st), np.array(sw)
    if n >= 2:
        mean = cyc.mean()
        r["cycle_mean"] = float(mean)
        r["cycle_dev_max"] = float(np.abs(cyc - mean).max() / mean)
        r["stance_mean"] = float(st.mean())
        r["swing_mean"] = float(sw.mean())
        r["duty"] = float((st / cyc).mean())
        r["grf_y_peak_bw"] = float(np.mean(peak))
        r["grf_y_peak_bw_range"] = (float(np.min(peak)), float(np.max(peak)))
        r["grf_x_early"] = float(np.mean(brake))
        r["grf_x_late"] = float(np.mean(prop))
        r["braking_then_propulsion"] = bool(np.all(np.array(brake) < 0) and np.all(np.array(prop) > 0))
        r["sol_peak_f0"] = float(np.mean(solpk))
        y2 = np.array(yield_)
        r["mg_early_dlce"] = float(y2[:, 0].mean())
        r["mg_early_dlmt"] = float(y2[:, 1].mean())
        r["mg_yield"] = bool(np.all(y2[:, 0] < 0) and np.all(y2[:, 1] > 0))
    else:
        for key in ("cycle_mean", "cycle_dev_max", "stance_mean", "swing_mean", "duty", "grf_y_peak_bw",
                    "grf_x_early", "grf_x_late", "sol_peak_f0", "mg_early_dlce", "mg_early_dlmt"):
            r[key] = float("nan")
        r["grf_y_peak_bw_range"] = (float("nan"),) * 2
        r["braking_then_propulsion"] = r["mg_yield"] = False
    r["periodic"] = bool(n >= 2 and r["cycle_dev_max"] <= 0.05)
    # the run covers the time asked and steps until its end: the last stride ends within 2 cycles
    last = s[-1] * dt + t[0] if len(s) else -1.0
    r["steps_to_end"] = bool(n >= 2 and r["duration"] - last <= 2 * r["cycle_mean"])
    r["walks"] = bool(r["pelvis_ok"] and r["stops_ok"] and r["periodic"] and r["steps_to_end"])
    r["like_a_cat"] = bool(n >= 2 and 0.6 <= r["cycle_mean"] <= 0.8 and 0.6 <= r["duty"] <= 0.7
                           and 0.4 <= r["grf_y_peak_bw"] <= 0.6 and r["braking_then_propulsion"]
                           and r["sol_peak_f0"] > 0.6 and r["mg_yield"])
    r["_strides"] = (s, e)
    return r


def rule_variant(controller, which, out):
    """Write controller (a cat_stepping.xml) to out with its stance -> swing rule reading the hip
    angle alone (which="hip") or the ankle extensors' Ib alone (which="ib"): the rule whose
    conditions hold both keeps only that kind; the time bound, if any, stays."""
    keep = {"hip": "joint", "ib": "afferent"}[which]
    tree = ET.parse(controller)
    done = 0
    for ph in tree.getroot().iter("phase"):
        for tr in ph.findall("transition"):
            kinds = {c.tag for c in tr}
            if {"joint", "afferent"} <= kinds:
                for c in list(tr):
                    if c.tag in ("joint", "afferent") and c.tag != keep:
                        tr.remove(c)
                done += 1
    if done == 0:
        raise ValueError(f"{controller}: no transition reads both a joint and an afferent")
    _staged(out, tree.write)
    return out


def _staged(out, write):
    """write(path) into a file beside out, moved onto out only once complete (as sinew's own
    outputs): a failed or interrupted write leaves no half file."""
    out = os.fspath(out)
    tmp = os.path.join(os.path.dirname(out) or ".", "." + os.path.basename(out) + f".{os.getpid()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _cycle_mean(x, t, s, n=100):
    """x over each stride (touchdown to touchdown) on n points of the stride's phase: mean, rows."""
    rows = []
    for a, c in zip(s[:-1], s[1:]):
        ph = (t[a:c] - t[a]) / (t[c] - t[a])
        rows.append(np.interp(np.linspace(0, 1, n), ph, x[a:c]))
    rows = np.array(rows)
    return rows.mean(axis=0), rows


def figure(dir, out, metrics=None, limb=None):
    """The stride figure of a walk (joint angles, ground reaction, MG and SOL lengths, Ia/II/Ib
    of the ankle extensors over the stride) written to out (PNG). Needs matplotlib."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m = metrics or stride_metrics(dir, limb=limb)
    s, e = m["_strides"]
    kin = _table(os.path.join(dir, "kinematics.csv"))
    con = _table(os.path.join(dir, "contacts.csv"), [f"{b}.grf_{a}" for b in PAW_BODIES for a in "xy"])
    mus = _table(os.path.join(dir, "muscles.csv"), ["mg.lce", "mg.lmt", "sol.lce", "sol.lmt"])
    aff = _table(os.path.join(dir, "afferents.csv"), [f"{n}.{a}" for n in ("sol", "mg") for a in ("ia", "ii", "ib")])
    t = kin["t"]
    ph = np.linspace(0, 100, 100)
    duty = 100 * m["duty"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))

    def shade(a):
        a.axvspan(0, duty, color="0.92")
        a.set_xlim(0, 100)
        a.set_xlabel("stride [% from touchdown; grey: stance]")
    for j, (name, conv, off) in enumerate((("hip_flexion", -1, 59.54), ("knee_extension", 1, 177.56),
                                          ("ankle_extension", 1, 178.16))):
        mean, _ = _cycle_mean(off + conv * np.degrees(kin[f"{name}.q"]), t, s)
        ax[0, 0].plot(ph, mean, label=name.split("_")[0])
    ax[0, 0].set_ylabel("included angle [deg]")
    ax[0, 0].legend()
    shade(ax[0, 0])
    fy, _ = _cycle_mean((con["foot.grf_y"] + con["digits.grf_y"]) / BW, t, s)
    fx, _ = _cycle_mean((con["foot.grf_x"] + con["digits.grf_x"]) / BW, t, s)
    ax[0, 1].plot(ph, fy, label="vertical")
    ax[0, 1].plot(ph, fx, label="fore-aft (+: propulsion)")
    ax[0, 1].axhline(0, color="k", lw=0.5)
    ax[0, 1].set_ylabel("paw ground reaction [body weight]")
    ax[0, 1].legend()
    shade(ax[0, 1])
    for n, c in (("mg", "C0"), ("sol", "C1")):
        lce, _ = _cycle_mean(mus[f"{n}.lce"], t, s)
        lmt, _ = _cycle_mean(mus[f"{n}.lmt"], t, s)
        ax[1, 0].plot(ph, 1e3 * (lce - lce[0]), c, label=f"{n.upper()} fascicle")
        ax[1, 0].plot(ph, 1e3 * (lmt - lmt[0]), c + "--", label=f"{n.upper()} musculotendon")
    ax[1, 0].set_ylabel("length change from touchdown [mm]")
    ax[1, 0].legend()
    shade(ax[1, 0])
    for n, ls in (("sol", "-"), ("mg", "--")):
        for a, c in (("ia", "C0"), ("ii", "C2"), ("ib", "C3")):
            x, _ = _cycle_mean(aff[f"{n}.{a}"], t, s)
            ax[1, 1].plot(ph, x, c + ls, label=f"{n.upper()} {a.capitalize()}")
    ax[1, 1].set_ylabel("afferent rate [pps]")
    ax[1, 1].legend(ncol=2, fontsize=8)
    shade(ax[1, 1])
    fig.suptitle(f"cat_treadmill under cat_stepping: cycle {m['cycle_mean']:.3f} s, stance "
                 f"{100 * m['duty']:.0f} %, {m['strides']} strides after {SETTLE:g} s")
    fig.tight_layout()
    _staged(out, lambda tmp: fig.savefig(tmp, dpi=100, format=os.path.splitext(out)[1][1:] or "png"))
    plt.close(fig)
    return out


def _report(m):
    f = lambda x: f"{x:.3f}"  # noqa: E731
    lines = [
        f"strides after {SETTLE:g} s: {m['strides']}",
        f"cycle {f(m['cycle_mean'])} s (max deviation {100 * m['cycle_dev_max']:.1f} %), stance {f(m['stance_mean'])} s,"
        f" swing {f(m['swing_mean'])} s, duty {100 * m['duty']:.1f} %",
        f"pelvis_y from standing ({1e3 * m['standing_height']:.2f} mm): {1e3 * m['pelvis_dev_min']:+.2f} .."
        f" {1e3 * m['pelvis_dev_max']:+.2f} mm",
        "longest rest on a stop: " + ", ".join(f"{k} {1e3 * v:.0f} ms" for k, v in m["stop_longest"].items()),
        f"vertical GRF peak {f(m['grf_y_peak_bw'])} BW (strides {f(m['grf_y_peak_bw_range'][0])}.."
        f"{f(m['grf_y_peak_bw_range'][1])}); fore-aft early {f(m['grf_x_early'])} N, late {f(m['grf_x_late'])} N",
        f"SOL peak force in stance {f(m['sol_peak_f0'])} F0 (F0 {m['sol_f0']:.2f} N)",
        f"MG in early stance: fascicle {1e3 * m['mg_early_dlce']:+.2f} mm, musculotendon {1e3 * m['mg_early_dlmt']:+.2f} mm",
        f"walks: {m['walks']} (pelvis {m['pelvis_ok']}, stops {m['stops_ok']}, periodic {m['periodic']},"
        f" steps to the end {m['steps_to_end']}); like a cat: {m['like_a_cat']}",
    ]
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m sinew.walk", description=__doc__.split("\n\n")[0])
    p.add_argument("dir")
    p.add_argument("--figure", metavar="OUT.png")
    p.add_argument("--limb", help="the run's limb file (default limbs/cat_treadmill.xml)")
    p.add_argument("--standing-height", type=float, default=STANDING_HEIGHT, metavar="M")
    a = p.parse_args(argv)
    try:
        m = stride_metrics(a.dir, limb=a.limb, standing_height=a.standing_height)
    except (OSError, ValueError) as e:
        print(f"sinew.walk: {e}", file=sys.stderr)
        return 2
    print(_report(m))
    if a.figure:
        try:
            figure(a.dir, a.figure, metrics=m)
        except ImportError:
            print("sinew.walk: --figure needs matplotlib", file=sys.stderr)
            return 1
    return 0 if m["walks"] else 1


if __name__ == "__main__":
    sys.exit(main())
