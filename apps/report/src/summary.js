// The summary at the top: headline numbers, pass criteria, metrics, limits reached, details.
import { el, num, valueWithUnit, vehicleColor } from './format.js';

const HEADLINES = [
  'rms position error', 'max position error', 'final position error', 'max tilt', 'max speed',
  'converged fraction', 'trials', 'guaranteed', 'counterexamples', 'omega 50', 'duration', 'cost',
  'max acceleration', 'smallest failed angle', 'pieces',
];

function vehicleName(data, i) {
  return i === null || i === undefined || i < 0 ? '' : (data.vehicles[i] ? data.vehicles[i].name : String(i));
}

function vehicleCell(data, i) {
  if (i === null || i === undefined || i < 0) return el('td', { class: 'ff-dim', text: data.vehicles.length > 1 ? 'all' : '' });
  return el('td', {}, el('span', { class: 'ff-vdot', style: `background:${vehicleColor(data, i)}` }), vehicleName(data, i));
}

function pill(passed) {
  if (passed === true) return el('span', { class: 'ff-pill pass', text: 'PASS' });
  if (passed === false) return el('span', { class: 'ff-pill fail', text: 'FAIL' });
  return el('span', { class: 'ff-pill none', text: 'n/a' });
}

function headlineCards(data) {
  const picked = [];
  for (const label of HEADLINES) {
    let m = data.metrics.find((x) => (x.vehicle === null || x.vehicle === undefined) && x.label === label);
    if (!m) {
      // Several vehicles: the largest value of the vehicles (errors, tilts, speeds).
      const own = data.metrics.filter((x) => x.label === label && typeof x.value === 'number');
      if (own.length) m = own.reduce((a, b) => (b.value > a.value ? b : a));
      if (m && own.length > 1) m = { ...m, worst: own.length };
    }
    if (m) picked.push(m);
    if (picked.length >= 6) break;
  }
  if (picked.length < 3) {
    for (const m of data.metrics) {
      if (!picked.includes(m) && picked.length < 6) picked.push(m);
    }
  }
  if (!picked.length) return null;
  return el('div', { class: 'ff-cards' }, picked.map((m) => {
    const v = valueWithUnit(m.value, m.unit);
    return el('div', { class: 'ff-card ff-stat' },
      el('div', { class: 'ff-k', text: m.label + (m.worst ? ` (largest of ${m.worst}: ${vehicleName(data, m.vehicle)})` : m.vehicle !== null && m.vehicle !== undefined ? ` (${vehicleName(data, m.vehicle)})` : '') }),
      el('div', { class: 'ff-v' }, v.text, el('span', { class: 'ff-u', text: v.unit })));
  }));
}

function criteriaCard(data) {
  const rows = data.criteria.map((c) => {
    const v = valueWithUnit(c.value, c.unit);
    const l = c.limit === null || c.limit === undefined ? null : valueWithUnit(c.limit, c.unit);
    return el('tr', {},
      el('td', {}, pill(c.passed)),
      el('td', { text: c.name }),
      vehicleCell(data, c.vehicle),
      el('td', { class: typeof c.value === 'number' ? 'num' : '' }, v.text + (v.unit ? ' ' + v.unit : '')),
      el('td', { class: 'num ff-dim' }, l ? `${c.comparison || ''} ${l.text}${l.unit ? ' ' + l.unit : ''}` : ''));
  });
  const passed = data.criteria.filter((c) => c.passed === true).length;
  return el('div', { class: 'ff-card', 'data-testid': 'criteria' },
    el('h3', {}, 'Pass criteria', el('span', { class: 'ff-count', text: data.criteria.length ? `${passed} of ${data.criteria.length} passed` : 'none stated' })),
    data.criteria.length
      ? el('table', { class: 'ff-table' },
        el('thead', {}, el('tr', {}, el('th', { text: '' }), el('th', { text: 'criterion' }), el('th', { text: data.vehicles.length > 1 ? 'vehicle' : '' }), el('th', { text: 'measured' }), el('th', { class: 'num', text: 'limit' }))),
        el('tbody', {}, rows))
      : el('div', { class: 'ff-pad ff-dim', text: 'This run states no pass criteria.' }));
}

// Rows by label, one column per vehicle (several vehicles), or a plain list (one).
function pivot(items) {
  const rows = new Map();
  for (const m of items) {
    if (!rows.has(m.label)) rows.set(m.label, new Map());
    rows.get(m.label).set(m.vehicle, m);
  }
  return rows;
}

function vehicleHeads(data) {
  return data.vehicles.map((v, i) => el('th', { class: 'num' }, el('span', { class: 'ff-vdot', style: `background:${vehicleColor(data, i)}` }), v.name));
}

function metricsCard(data) {
  if (!data.metrics.length) return null;
  const global = data.metrics.filter((m) => m.vehicle === null || m.vehicle === undefined);
  const own = data.metrics.filter((m) => !(m.vehicle === null || m.vehicle === undefined));
  const rows = global.map((m) => {
    const v = valueWithUnit(m.value, m.unit);
    return el('tr', {}, el('td', { text: m.label }), el('td', { class: 'num' }, v.text), el('td', { class: 'ff-dim', text: v.unit }));
  });
  const tables = [];
  if (rows.length) tables.push(el('table', { class: 'ff-table' }, el('tbody', {}, rows)));
  if (own.length) {
    const byLabel = pivot(own);
    tables.push(el('table', { class: 'ff-table' }, el('thead', {}, el('tr', {}, el('th', { text: 'per vehicle' }), vehicleHeads(data), el('th', { text: '' }))),
      el('tbody', {}, [...byLabel].map(([label, cells]) => {
      const any = [...cells.values()][0];
      const unit = valueWithUnit(any.value, any.unit).unit;
      return el('tr', {}, el('td', { text: label }),
        data.vehicles.map((_, i) => el('td', { class: 'num' }, cells.has(i) ? valueWithUnit(cells.get(i).value, cells.get(i).unit).text : '')),
        el('td', { class: 'ff-dim', text: unit }));
    }))));
  }
  return el('div', { class: 'ff-card', 'data-testid': 'metrics' },
    el('h3', {}, 'Metrics', el('span', { class: 'ff-count', text: 'as the run wrote them' })),
    tables);
}

function limitBar(r) {
  const frac = typeof r.limit === 'number' && r.limit !== 0 ? Math.max(0, Math.min(1, r.value / r.limit)) : null;
  return frac === null ? null : el('div', { class: 'ff-bar' + (r.reached ? ' hit' : frac > 0.85 ? ' warn' : '') },
    el('span', { style: `width:${(100 * frac).toFixed(1)}%` }));
}

function limitsCard(data) {
  if (!data.limits_reached.length) return null;
  const hits = data.limits_reached.filter((r) => r.reached).length;
  const limitText = (r) => (typeof r.limit === 'number' ? `${num(r.limit)} ${r.unit}` : 'no limit set');
  let table;
  if (data.vehicles.length > 1) {
    const rows = [...pivot(data.limits_reached)].map(([label, cells]) => {
      const first = [...cells.values()][0];
      return el('tr', {}, el('td', { text: label }),
        data.vehicles.map((_, i) => {
          const r = cells.get(i);
          if (!r) return el('td');
          return el('td', { class: 'num', title: r.note || '' }, r.reached ? el('span', { class: 'ff-pill warn', text: 'AT LIMIT' }) : null, ` ${num(r.value)}`, limitBar(r));
        }),
        el('td', { class: 'num ff-dim', text: limitText(first) }));
    });
    table = el('table', { class: 'ff-table' },
      el('thead', {}, el('tr', {}, el('th', { text: 'quantity (over the whole log)' }), vehicleHeads(data), el('th', { class: 'num', text: 'limit' }))),
      el('tbody', {}, rows));
  } else {
    table = el('table', { class: 'ff-table' },
      el('thead', {}, el('tr', {}, el('th', { text: '' }), el('th', { text: 'quantity (over the whole log)' }), el('th', { class: 'num', text: 'reached' }), el('th', { class: 'num', text: 'limit' }))),
      el('tbody', {}, data.limits_reached.map((r) => el('tr', {},
        el('td', {}, r.reached ? el('span', { class: 'ff-pill warn', text: 'AT LIMIT' }) : el('span', { class: 'ff-pill none', text: 'within' })),
        el('td', {}, r.label, r.note ? el('div', { class: 'ff-dim', style: 'font-size:11.5px', text: r.note }) : null),
        el('td', { class: 'num' }, `${num(r.value)} ${r.unit}`, limitBar(r)),
        el('td', { class: 'num ff-dim', text: limitText(r) })))));
  }
  return el('div', { class: 'ff-card', 'data-testid': 'limits' },
    el('h3', {}, 'Limits reached', el('span', { class: 'ff-count', text: hits ? `${hits} at the limit` : 'none at the limit' })),
    table);
}

function detailsCard(data) {
  if (!data.details.length && !data.notes.length) return null;
  return el('div', { class: 'ff-card' },
    data.notes.length ? el('ul', { class: 'ff-notes' }, data.notes.map((n) => el('li', { text: n }))) : null,
    data.details.length
      ? el('details', { class: 'ff-details' }, el('summary', { text: `Run details (${data.details.length} keys of summary.json)` }),
        el('table', { class: 'ff-table' }, el('tbody', {}, data.details.map(([k, v]) => el('tr', {}, el('td', { class: 'ff-mono', text: k }), el('td', { class: 'ff-mono', text: v }))))))
      : null);
}

export function renderSummary(data) {
  const left = el('div', { style: 'display:flex;flex-direction:column;gap:16px' }, criteriaCard(data), limitsCard(data));
  const right = el('div', { style: 'display:flex;flex-direction:column;gap:16px' }, metricsCard(data), detailsCard(data));
  return el('section', { class: 'ff-section', id: 'ff-summary' },
    headlineCards(data),
    el('div', { class: 'ff-summary-grid' }, left, right));
}
