// Colours and number formatting shared by every part of the page (figures.py keeps the same
// palette so that the paper figures match the report).
export const COMPONENT = ['#e4572e', '#17a673', '#2f6fdf', '#7c3aed', '#f59e0b', '#0891b2', '#db2777', '#65a30d'];
export const VEHICLE = ['#2563eb', '#ea580c', '#16a34a', '#9333ea', '#0d9488', '#e11d48', '#ca8a04', '#4f46e5'];
export const NAMED = { limit: '#b91c1c', guide: '#9ca3af', good: '#16a34a', bad: '#dc2626', ink: '#111827' };
export const PHASE = ['#dbeafe', '#fef3c7', '#dcfce7', '#fce7f3', '#ede9fe', '#ffedd5', '#ccfbf1', '#f1f5f9'];

export function vehicleColor(data, i) {
  const v = data.vehicles && data.vehicles[i];
  return (v && v.color) || VEHICLE[i % VEHICLE.length];
}

// "c3" component colour, "v1" vehicle colour, a named colour or a CSS colour.
export function color(data, key) {
  if (!key) return COMPONENT[0];
  if (/^c\d+$/.test(key)) return COMPONENT[Number(key.slice(1)) % COMPONENT.length];
  if (/^v\d+$/.test(key)) return vehicleColor(data, Number(key.slice(1)));
  return NAMED[key] || key;
}

// Four significant digits, without exponent for ordinary magnitudes.
export function num(v, digits = 4) {
  if (v === null || v === undefined) return '';
  if (typeof v !== 'number') return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e-3 && a < 1e6) {
    const s = Number(v.toPrecision(digits));
    return String(s);
  }
  return v.toExponential(digits - 1);
}

export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k === 'style') e.style.cssText = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return e;
}

// Degrees for angles stated in radians (the unit suffix _rad), for reading.
export function valueWithUnit(value, unit) {
  if (typeof value !== 'number') return { text: value === null || value === undefined ? '' : String(value), unit: '' };
  if (unit === 'rad') return { text: num(value * 180 / Math.PI), unit: 'deg' };
  return { text: num(value), unit: unit || '' };
}
