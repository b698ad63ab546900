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
    const m = data.metrics.find((x) => (x.vehicle === null || x.vehicle === undefined) && x.label === label);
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
      el('div', { class: 'ff-k', text: m.label + (m.vehicle !== null && m.vehicle !== undefined ? ` (${vehicleName(data, m.vehicle)})` : '') }),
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

function metricsCard(data) {
  if (!data.metrics.length) return null;
  const rows = data.metrics.map((m) => {
    const v = valueWithUnit(m.value, m.unit);
    return el('tr', {}, el('td', { text: m.label }), vehicleCell(data, m.vehicle), el('td', { class: 'num' }, v.text), el('td', { class: 'ff-dim', text: v.unit }));
  });
  return el('div', { class: 'ff-card', 'data-testid': 'metrics' },
    el('h3', {}, 'Metrics', el('span', { class: 'ff-count', text: 'as the run wrote them' })),
    el('table', { class: 'ff-table' }, el('tbody', {}, rows)));
}

function limitsCard(data) {
  if (!data.limits_reached.length) return null;
  const rows = data.limits_reached.map((r) => {
    const frac = typeof r.limit === 'number' && r.limit !== 0 ? Math.max(0, Math.min(1, r.value / r.limit)) : null;
    const bar = frac === null ? null : el('div', { class: 'ff-bar' + (r.reached ? ' hit' : frac > 0.85 ? ' warn' : '') },
      el('span', { style: `width:${(100 * frac).toFixed(1)}%` }));
    return el('tr', {},
      el('td', {}, r.reached ? el('span', { class: 'ff-pill warn', text: 'AT LIMIT' }) : el('span', { class: 'ff-pill none', text: 'within' })),
      el('td', {}, r.label, r.note ? el('div', { class: 'ff-dim', style: 'font-size:11.5px', text: r.note }) : null),
      vehicleCell(data, r.vehicle),
      el('td', { class: 'num' }, `${num(r.value)} ${r.unit}`, bar),
      el('td', { class: 'num ff-dim', text: typeof r.limit === 'number' ? `${num(r.limit)} ${r.unit}` : 'no limit set' }));
  });
  const hits = data.limits_reached.filter((r) => r.reached).length;
  return el('div', { class: 'ff-card', 'data-testid': 'limits' },
    el('h3', {}, 'Limits reached', el('span', { class: 'ff-count', text: hits ? `${hits} at the limit` : 'none at the limit' })),
    el('table', { class: 'ff-table' },
      el('thead', {}, el('tr', {}, el('th', { text: '' }), el('th', { text: 'quantity (over the whole log)' }), el('th', { text: data.vehicles.length > 1 ? 'vehicle' : '' }), el('th', { class: 'num', text: 'reached' }), el('th', { class: 'num', text: 'limit' }))),
      el('tbody', {}, rows)));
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
