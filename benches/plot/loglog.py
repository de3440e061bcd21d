#!/usr/bin/env python3
"""loglog.py: draws a log-log plot of time against size from a TSV, as a standalone SVG.

    python3 benches/plot/loglog.py [--note TEXT] [--title TEXT] IN.tsv OUT.svg

Python 3 standard library only (the SVG is written by hand). IN.tsv is what
benches/elevator_scaling.sh writes: comment lines `# key: value` (the keys `title`, `note`,
`machine`, `date` and `timeout` are used when present), one header line
`impl<TAB>F<TAB>seconds`, then one row per measurement; a `seconds` that is not a number
(`timeout`, `out of stack`, `FAIL`, `error`) is a point that was not reached: it is left off
the polyline and named in the legend (a timeout is also a cross on the dashed timeout
line, from the `timeout` comment). OUT.svg has log-log axes with a gridline and a label
at every decade, one polyline with markers per implementation (in the order they first
appear), a legend, a title and a note (--note, else the TSV's `note`, else its `machine`
and `date`). It also prints, per implementation, the slope of log(time) against log(F)
between its last two measured points (time grows as F^slope there).
"""
import math
import sys
from xml.sax.saxutils import escape

DEFAULT_TITLE = "elevator(F), first execution: time against F"
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"]
MARKERS = ["circle", "square", "triangle", "diamond", "circle", "square", "triangle"]


def read_tsv(path):
    meta, series, order, missing = {}, {}, [], {}
    header_seen = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if not line.strip():
                continue
            if line.startswith("#"):
                key, sep, value = line[1:].partition(":")
                if sep:
                    meta[key.strip().lower()] = value.strip()
                continue
            fields = line.split("\t")
            if not header_seen and fields[:2] == ["impl", "F"]:
                header_seen = True
                continue
            if len(fields) < 3:
                raise SystemExit(f"loglog.py: {path}: bad line {line!r}")
            impl, size, seconds = fields[0], float(fields[1]), fields[2]
            if impl not in series:
                series[impl], missing[impl] = [], []
                order.append(impl)
            try:
                value = float(seconds)
            except ValueError:
                value = None
            if value is not None and value > 0 and math.isfinite(value):
                series[impl].append((size, value))
            else:
                missing[impl].append((size, seconds))
    for impl in order:
        series[impl].sort()
    return meta, order, series, missing


def slope(points):
    """Slope of log t against log F between the last two points, or None."""
    if len(points) < 2:
        return None
    (f1, t1), (f2, t2) = points[-2], points[-1]
    if f1 == f2:
        return None
    return (math.log10(t2) - math.log10(t1)) / (math.log10(f2) - math.log10(f1))


def decade_label(k):
    """A decade 10^k as a plain number: 0.001, 0.1, 1, 10, 10000."""
    if k >= 0:
        return str(10 ** k)
    return "0." + "0" * (-k - 1) + "1"


def marker(shape, x, y, colour, r=4.0):
    if shape == "circle":
        return f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r:.1f}" fill="{colour}"/>'
    if shape == "square":
        return (f'<rect x="{x - r:.1f}" y="{y - r:.1f}" width="{2 * r:.1f}" height="{2 * r:.1f}"'
                f' fill="{colour}"/>')
    if shape == "triangle":
        h = r * 1.2
        return (f'<polygon points="{x:.1f},{y - h:.1f} {x - h:.1f},{y + h * 0.8:.1f} '
                f'{x + h:.1f},{y + h * 0.8:.1f}" fill="{colour}"/>')
    h = r * 1.3  # diamond
    return (f'<polygon points="{x:.1f},{y - h:.1f} {x + h:.1f},{y:.1f} {x:.1f},{y + h:.1f} '
            f'{x - h:.1f},{y:.1f}" fill="{colour}"/>')


def main(argv):
    note = title = None
    args = []
    i = 0
    while i < len(argv):
        if argv[i] in ("--note", "--title") and i + 1 < len(argv):
            if argv[i] == "--note":
                note = argv[i + 1]
            else:
                title = argv[i + 1]
            i += 2
        else:
            args.append(argv[i])
            i += 1
    if len(args) != 2:
        sys.stderr.write(__doc__)
        return 2
    tsv, svg_path = args
    meta, order, series, missing = read_tsv(tsv)
    title = title or meta.get("title") or DEFAULT_TITLE
    if note is None:
        note = meta.get("note") or "; ".join(
            v for v in (meta.get("machine"), meta.get("date")) if v)
    timeout = None
    try:
        timeout = float(meta.get("timeout", "").split()[0])
    except (ValueError, IndexError):
        pass

    xs = [f for impl in order for f, _ in series[impl]] + \
         [f for impl in order for f, _ in missing[impl]]
    ys = [t for impl in order for _, t in series[impl]]
    if not ys:
        raise SystemExit(f"loglog.py: {tsv}: no measured points")
    if timeout and any(missing[impl] for impl in order):
        ys.append(timeout)  # the timeout line is drawn when some point reached it
    x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    if x1 == x0:
        x1 += 1
    if y1 == y0:
        y1 += 1

    width, height = 880, 560
    left, right, top, bottom = 80, 290, 56, 84  # the legend sits in the right margin
    pw, ph = width - left - right, height - top - bottom

    pad = 0.04  # decades of room around the outermost decades, so no point sits on the frame

    def px(f):
        return left + (math.log10(f) - x0 + pad) / (x1 - x0 + 2 * pad) * pw

    def py(t):
        return top + (y1 + pad - math.log10(t)) / (y1 - y0 + 2 * pad) * ph

    out = []
    emit = out.append
    emit('<?xml version="1.0" encoding="UTF-8"?>')
    emit(f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
         f'viewBox="0 0 {width} {height}" font-family="Helvetica, Arial, sans-serif" '
         f'font-size="13">')
    emit(f'<title>{escape(title)}</title>')
    emit(f'<rect x="0" y="0" width="{width}" height="{height}" fill="#ffffff"/>')
    emit(f'<text x="{left + pw / 2:.1f}" y="30" text-anchor="middle" font-size="17" '
         f'font-weight="bold">{escape(title)}</text>')

    # Minor gridlines at 2..9 times each decade, then decade gridlines with labels.
    emit('<g stroke="#eeeeee" stroke-width="1">')
    for k in range(x0, x1):
        for m in range(2, 10):
            x = px(m * 10.0 ** k)
            emit(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{top + ph}"/>')
    for k in range(y0, y1):
        for m in range(2, 10):
            y = py(m * 10.0 ** k)
            emit(f'<line x1="{left}" y1="{y:.1f}" x2="{left + pw}" y2="{y:.1f}"/>')
    emit('</g>')
    emit('<g stroke="#bbbbbb" stroke-width="1">')
    for k in range(x0, x1 + 1):
        x = px(10.0 ** k)
        emit(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{top + ph}"/>')
    for k in range(y0, y1 + 1):
        y = py(10.0 ** k)
        emit(f'<line x1="{left}" y1="{y:.1f}" x2="{left + pw}" y2="{y:.1f}"/>')
    emit('</g>')
    emit('<g fill="#333333">')
    for k in range(x0, x1 + 1):
        emit(f'<text x="{px(10.0 ** k):.1f}" y="{top + ph + 20}" text-anchor="middle">'
             f'{decade_label(k)}</text>')
    for k in range(y0, y1 + 1):
        emit(f'<text x="{left - 8}" y="{py(10.0 ** k) + 4:.1f}" text-anchor="end">'
             f'{decade_label(k)}</text>')
    emit('</g>')
    emit(f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" '
         f'stroke="#333333" stroke-width="1"/>')
    emit(f'<text x="{left + pw / 2:.1f}" y="{top + ph + 44}" text-anchor="middle">'
         f'F (floors, log scale)</text>')
    emit(f'<text transform="translate(22 {top + ph / 2:.1f}) rotate(-90)" '
         f'text-anchor="middle">seconds (log scale)</text>')

    if timeout and any(missing[impl] for impl in order):
        y = py(timeout)
        emit(f'<line x1="{left}" y1="{y:.1f}" x2="{left + pw}" y2="{y:.1f}" stroke="#888888" '
             f'stroke-width="1.2" stroke-dasharray="6 4"/>')
        emit(f'<text x="{left + 6}" y="{y - 6:.1f}" fill="#666666" font-size="12">'
             f'timeout ({timeout:g} s)</text>')

    # One polyline with markers per implementation; the legend in the right margin.
    summary = []
    ly = top + 8
    for n, impl in enumerate(order):
        colour, shape = COLOURS[n % len(COLOURS)], MARKERS[n % len(MARKERS)]
        points = series[impl]
        if len(points) > 1:
            path = " ".join(f"{px(f):.1f},{py(t):.1f}" for f, t in points)
            emit(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for f, t in points:
            emit(marker(shape, px(f), py(t), colour))
        if timeout:  # a cross on the timeout line where a run passed it
            for f, why in missing[impl]:
                if why == "timeout":
                    x, y = px(f), py(timeout)
                    emit(f'<path d="M{x - 5:.1f},{y - 5:.1f} L{x + 5:.1f},{y + 5:.1f} '
                         f'M{x - 5:.1f},{y + 5:.1f} L{x + 5:.1f},{y - 5:.1f}" stroke="{colour}" '
                         f'stroke-width="2.5"/>')
        s = slope(points)
        if s is not None:
            (fa, _), (fb, _) = points[-2], points[-1]
            summary.append(f"{impl}: slope {s:.2f} between F={fa:g} and F={fb:g}")
        else:
            summary.append(f"{impl}: fewer than two measured points, no slope")
        for f, why in missing[impl]:
            summary[-1] += f"; F={f:g}: {why}"
        lx = left + pw + 20
        emit(f'<line x1="{lx}" y1="{ly:.1f}" x2="{lx + 28}" y2="{ly:.1f}" stroke="{colour}" '
             f'stroke-width="2"/>')
        emit(marker(shape, lx + 14, ly, colour))
        emit(f'<text x="{lx + 36}" y="{ly + 4:.1f}">{escape(impl)}</text>')
        extra = []
        if s is not None:
            extra.append(f"last slope {s:.2f}")
        if missing[impl]:
            f, why = missing[impl][0]
            extra.append(f"{why} at F={f:g}")
        if extra:
            emit(f'<text x="{lx + 36}" y="{ly + 20:.1f}" fill="#555555" font-size="11">'
                 f'{escape(", ".join(extra))}</text>')
        ly += 42

    if note:
        emit(f'<text x="{left}" y="{height - 14}" fill="#555555" font-size="11">'
             f'{escape(note)}</text>')
    emit('</svg>')
    with open(svg_path, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")
    print(f"wrote {svg_path}")
    for line in summary:
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
