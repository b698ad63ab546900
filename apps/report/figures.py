# Figures for papers from a flatflight report: every plot of report.html as PNG (300 dpi) and
# SVG, drawn by matplotlib from the data the report inlines (the same plot specs, limits,
# phases and contacts), and the 3D paths with the world.
#
#   python3 figures.py REPORT.html OUT_DIR       (flatflight report DIR --figures runs it)
#
# Needs matplotlib (Debian: python3-matplotlib). Prints the files it wrote.
import json
import math
import os
import re
import sys

COMPONENT = ['#e4572e', '#17a673', '#2f6fdf', '#7c3aed', '#f59e0b', '#0891b2', '#db2777', '#65a30d']
VEHICLE = ['#2563eb', '#ea580c', '#16a34a', '#9333ea', '#0d9488', '#e11d48', '#ca8a04', '#4f46e5']
NAMED = {'limit': '#b91c1c', 'guide': '#9ca3af', 'good': '#16a34a', 'bad': '#dc2626', 'ink': '#111827'}
PHASE = ['#dbeafe', '#fef3c7', '#dcfce7', '#fce7f3', '#ede9fe', '#ffedd5', '#ccfbf1', '#f1f5f9']
DASH = {'solid': '-', 'dash': '--', 'dot': ':', 'dashdot': '-.'}
MARKER = {'circle': 'o', 'x': 'x', 'circle-open': 'o', 'diamond': 'D', 'square': 's'}


def fail(message):
    sys.stderr.write('figures: error: %s\n' % message)
    sys.exit(1)


def load(path):
    try:
        with open(path, encoding='utf-8') as f:
            page = f.read()
    except OSError as e:
        fail('cannot read %s: %s' % (path, e))
    m = re.search(r'<script type="application/json" id="ff-data">(.*?)</script>', page, re.S)
    if not m:
        fail('%s holds no report data (not a flatflight report)' % path)
    data = json.loads(m.group(1))
    by_id = {p['id']: p for g in data.get('groups', []) for p in g['plots']}
    for g in data.get('groups', []):
        for p in g['plots']:
            traces = []
            for t in p['traces']:
                if 'ref' in t:
                    base = dict(by_id[t['ref']['plot']]['traces'][t['ref']['trace']])
                    base.update({k: v for k, v in t.items() if k != 'ref'})
                    t = base
                traces.append(t)
            p['traces'] = traces
    return data


def color(data, key):
    if not key:
        return COMPONENT[0]
    if re.fullmatch(r'c\d+', key):
        return COMPONENT[int(key[1:]) % len(COMPONENT)]
    if re.fullmatch(r'v\d+', key):
        i = int(key[1:])
        v = data.get('vehicles', [])
        return (v[i].get('color') if i < len(v) else None) or VEHICLE[i % len(VEHICLE)]
    return NAMED.get(key, key)


def mathtext(label):
    # "(m/s^2)" -> "(m/s$^2$)": units read as they are printed in papers.
    return re.sub(r'\^(-?\d+)', r'$^{\1}$', label)


def draw_plot(plt, data, group, plot, out_dir):
    fig, ax = plt.subplots(figsize=(6.4, 3.0) if plot['type'] == 'time' else (5.4, 4.2))
    lo, hi = math.inf, -math.inf
    for t in plot['traces']:
        if t.get('mode') != 'heatmap' and t['y']:
            ys = [y for y in t['y'] if y is not None]
            lo, hi = min(lo, min(ys)), max(hi, max(ys))
    for t in plot['traces']:
        c = color(data, t.get('color'))
        mode = t.get('mode', 'lines')
        if mode == 'bar':
            ax.bar(t['x'], t['y'], width=t.get('width'), color=c, alpha=0.85, edgecolor='white', linewidth=0.5, label=t['name'])
        elif mode == 'heatmap':
            import numpy as np
            z = np.array([[math.nan if v is None else v for v in row] for row in t['z']])
            x, y = t['x'], t['y']
            dx = x[1] - x[0] if len(x) > 1 else 1
            dy = y[1] - y[0] if len(y) > 1 else 1
            from matplotlib.colors import LinearSegmentedColormap
            cmap = LinearSegmentedColormap.from_list('basin', ['#b91c1c', '#fde68a', '#15803d'])
            im = ax.imshow(z, origin='lower', aspect='auto', cmap=cmap, vmin=0, vmax=1,
                           extent=[x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2])
            fig.colorbar(im, ax=ax, label='converged fraction')
        elif mode == 'markers':
            sym = t.get('symbol', 'circle')
            open_ = 'open' in sym
            ax.scatter(t['x'], t['y'], s=(t.get('size', 5) * 1.4) ** 2 / 4, marker=MARKER.get(sym, 'o'),
                       facecolors='none' if open_ else c, edgecolors=c, linewidths=0.8 if open_ or sym == 'x' else 0,
                       alpha=0.8, label=t['name'], zorder=3)
        else:
            ax.plot(t['x'], t['y'], color=c, linestyle=DASH.get(t.get('dash', 'solid'), '-'),
                    linewidth=t.get('width', 1.1 if t.get('dash') == 'dot' else 1.3), label=t['name'])
    span = hi - lo if hi > lo else max(abs(hi), 1e-9)
    for h in plot.get('hlines', []):
        if math.isfinite(lo) and (h['y'] > hi + 2 * span or h['y'] < lo - 2 * span):
            continue
        c = color(data, h.get('color'))
        ax.axhline(h['y'], color=c, linestyle=DASH.get(h.get('dash', 'dash'), '--'), linewidth=1.0)
        ax.annotate('%s %.4g' % (h['label'], h['y']), xy=(1, h['y']), xycoords=('axes fraction', 'data'),
                    ha='right', va='bottom', fontsize=7, color=c)
    if plot['type'] == 'time':
        v = group.get('vehicle')
        names = []
        seen = set()
        for p in data.get('phases', []):
            if v is not None and p['vehicle'] not in (v, -1):
                continue
            if p['name'] not in names:
                names.append(p['name'])
            key = (p['name'], p['start'], p['end'])
            if key in seen:
                continue
            seen.add(key)
            ax.axvspan(p['start'], p['end'], color=PHASE[names.index(p['name']) % len(PHASE)], alpha=0.7, zorder=0, linewidth=0)
            ax.annotate(p['name'], xy=((p['start'] + p['end']) / 2, 1), xycoords=('data', 'axes fraction'),
                        ha='center', va='top', fontsize=7, color='#475569')
        for w in data.get('waypoints', []):
            ax.axvline(w['t'], color='#cbd5e1', linestyle=':', linewidth=0.8, zorder=0)
        for c in data.get('contacts', []):
            if v is None or v in c['vehicles']:
                ax.axvline(c['time'], color='#dc2626', linestyle='-.', linewidth=1.0)
        tr = data.get('time_range')
        if tr and tr[1] > tr[0]:
            ax.set_xlim(tr[0], tr[1])
    if plot.get('x_range'):
        ax.set_xlim(*plot['x_range'])
    if plot.get('y_range'):
        ax.set_ylim(*plot['y_range'])
    ax.set_xlabel(mathtext(plot['x_label']))
    ax.set_ylabel(mathtext(plot['y_label']))
    ax.set_title(plot['title'], fontsize=9, loc='left')
    ax.grid(True, color='#eef0f3', linewidth=0.6)
    ax.set_axisbelow(True)
    for s in ('top', 'right'):
        ax.spines[s].set_visible(False)
    labelled = [t for t in plot['traces'] if t.get('mode') != 'heatmap']
    if len(labelled) > 1 and plot['type'] == 'time':
        ax.legend(fontsize=7, ncol=min(4, len(labelled)), frameon=False, loc='upper left')
    elif len(labelled) > 1:
        ax.legend(fontsize=7, ncol=2, frameon=False, loc='upper center', bbox_to_anchor=(0.5, -0.14))
    fig.tight_layout()
    written = []
    for ext in ('png', 'svg'):
        path = os.path.join(out_dir, '%s.%s' % (plot['id'], ext))
        fig.savefig(path, dpi=300 if ext == 'png' else None, bbox_inches='tight')
        written.append(path)
    plt.close(fig)
    return written


def window_bars(w):
    import numpy as np
    n = np.array(w['normal'], float); n /= np.linalg.norm(n)
    l = np.array(w['long_axis'], float); l -= n * l.dot(n); l /= np.linalg.norm(l)
    s = np.cross(n, l)
    c = np.array(w['center'], float)
    a, b, f = w['long_side'] / 2, w['short_side'] / 2, w['frame_width']
    inner = [c + l * x + s * y for x, y in ((-a, -b), (a, -b), (a, b), (-a, b), (-a, -b))]
    outer = [c + l * x + s * y for x, y in ((-a - f, -b - f), (a + f, -b - f), (a + f, b + f), (-a - f, b + f), (-a - f, -b - f))]
    return inner, outer


def draw_paths(plt, data, out_dir):
    vehicles = data.get('vehicles', [])
    if not vehicles:
        return []
    fig = plt.figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot(projection='3d')
    pts = []
    for i, v in enumerate(vehicles):
        c = color(data, 'v%d' % i)
        if v.get('reference'):
            r = v['reference']
            ax.plot(r['x'], r['y'], r['z'], color='#475569', linestyle='--', linewidth=0.9, label='reference' if i == 0 else None)
        p = v['path']
        ax.plot(p['x'], p['y'], p['z'], color=c, linewidth=1.4, label='%s (flown)' % v['name'])
        pts += list(zip(p['x'], p['y'], p['z']))
    world = data.get('world') or {}
    for b in world.get('boxes', []):
        (x0, y0, z0), (x1, y1, z1) = b['min'], b['max']
        for xs, ys, zs in (([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], [z0] * 5), ([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], [z1] * 5)):
            ax.plot(xs, ys, zs, color='#64748b', linewidth=0.8)
        for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
            ax.plot([x, x], [y, y], [z0, z1], color='#64748b', linewidth=0.8)
    for w in world.get('windows', []):
        inner, outer = window_bars(w)
        for ring in (inner, outer):
            ax.plot([q[0] for q in ring], [q[1] for q in ring], [q[2] for q in ring], color='#f59e0b', linewidth=1.6)
        pts.append(tuple(w['center']))
    wp = data.get('waypoints', [])
    if wp:
        ax.scatter([w['position'][0] for w in wp], [w['position'][1] for w in wp], [w['position'][2] for w in wp],
                   s=12, facecolors='white', edgecolors='#0f172a', linewidths=0.8, label='waypoints', depthshade=False)
    if pts:
        lo = [min(q[k] for q in pts) for k in range(3)]
        hi = [max(q[k] for q in pts) for k in range(3)]
        half = max(hi[k] - lo[k] for k in range(3)) / 2 or 0.5
        mid = [(lo[k] + hi[k]) / 2 for k in range(3)]
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(max(0.0, mid[2] - half) if lo[2] >= 0 else mid[2] - half, mid[2] + half)
    ax.set_xlabel('x (m)'); ax.set_ylabel('y (m)'); ax.set_zlabel('z (m)')
    ax.view_init(elev=24, azim=-125)
    ax.legend(fontsize=7, loc='upper left', frameon=False)
    ax.set_title('Paths (world frame, z up)', fontsize=9, loc='left')
    fig.tight_layout()
    written = []
    for ext in ('png', 'svg'):
        path = os.path.join(out_dir, 'paths-3d.%s' % ext)
        fig.savefig(path, dpi=300 if ext == 'png' else None, bbox_inches='tight')
        written.append(path)
    plt.close(fig)
    return written


def main(argv):
    if len(argv) != 3:
        sys.stderr.write('usage: figures.py REPORT.html OUT_DIR\n')
        return 2
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        fail('needs matplotlib (Debian: apt-get install python3-matplotlib)')
    plt.rcParams.update({'font.size': 8.5, 'axes.titlesize': 9, 'axes.labelsize': 8.5, 'svg.fonttype': 'none',
                         'axes.edgecolor': '#9ca3af', 'xtick.color': '#374151', 'ytick.color': '#374151'})
    data = load(argv[1])
    out_dir = argv[2]
    os.makedirs(out_dir, exist_ok=True)
    written = draw_paths(plt, data, out_dir)
    for g in data.get('groups', []):
        for p in g['plots']:
            written += draw_plot(plt, data, g, p, out_dir)
    for w in written:
        print('figure: %s' % w)
    return 0


if __name__ == '__main__' or __name__ == '<stdin>':
    sys.exit(main(sys.argv))
