// Writes a synthetic multi-vehicle run folder in the report's input contract (docs/report.md):
//   node synthetic_run.mjs DIR [--vehicles N] [--duration S] [--rate HZ]
// N vehicles fly offset circles at 1 m radius; each log has every column the contract reads
// (pose, velocity, quaternion with the tilt that the acceleration needs, body rates, thrust,
// rotor speeds actual and commanded, reference, position and attitude errors, a basin
// margin); summary.json holds per-vehicle metrics and criteria, controller phases and
// contacts; world.json holds boxes, a polytope and a window. Deterministic.
import { mkdirSync, writeFileSync, createWriteStream } from 'node:fs';
import { join } from 'node:path';
import { once } from 'node:events';

const args = process.argv.slice(2);
const dir = args[0];
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? Number(args[i + 1]) : fallback;
};
const vehicles = opt('--vehicles', 4);
const duration = opt('--duration', 20);
const rate = opt('--rate', 100);
if (!dir) {
  console.error('usage: node synthetic_run.mjs DIR [--vehicles N] [--duration S] [--rate HZ]');
  process.exit(2);
}
mkdirSync(dir, { recursive: true });

const g = 9.81, mass = 0.03, hoverW = 1788.55, kF = mass * g / (4 * hoverW * hoverW);
const f = (v) => (Math.abs(v) < 1e-12 ? '0' : v.toPrecision(9).replace(/\.?0+(e|$)/, '$1'));
const names = Array.from({ length: vehicles }, (_, i) => `cf${i + 1}`);
const samples = Math.floor(duration * rate) + 1;
const omega = (2 * Math.PI) / 8;  // one lap in 8 s

async function writeLog(i) {
  const cx = 2.5 * (i % 2), cy = 2.5 * Math.floor(i / 2), phase = (i * Math.PI) / 2;
  const out = createWriteStream(join(dir, `${names[i]}.csv`));
  out.write('t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,thrust,mx,my,mz,w1,w2,w3,w4,w1_cmd,w2_cmd,w3_cmd,w4_cmd,x_ref,y_ref,z_ref,yaw_ref,position_error,attitude_error,tracking_rate_margin\n');
  let buf = '';
  for (let k = 0; k < samples; k++) {
    const t = k / rate;
    const a = omega * t + phase;
    const wobble = 0.02 * Math.sin(3.1 * t + i);
    const x = cx + Math.cos(a), y = cy + Math.sin(a), z = 1 + 0.3 * Math.sin(0.5 * t + i) + wobble;
    const vx = -omega * Math.sin(a), vy = omega * Math.cos(a), vz = 0.15 * Math.cos(0.5 * t + i);
    const ax = -omega * omega * Math.cos(a), ay = -omega * omega * Math.sin(a), az = -0.075 * Math.sin(0.5 * t + i);
    // b3 along a + g e3; yaw 0: R = Rz(0) R(tilt) built from b3 and c = e1.
    const tx = ax, ty = ay, tz = az + g, tn = Math.hypot(tx, ty, tz);
    const b3 = [tx / tn, ty / tn, tz / tn];
    const c = [1, 0, 0];
    let b2 = [b3[1] * c[2] - b3[2] * c[1], b3[2] * c[0] - b3[0] * c[2], b3[0] * c[1] - b3[1] * c[0]];
    const n2 = Math.hypot(...b2);
    b2 = b2.map((v) => v / n2);
    const b1 = [b2[1] * b3[2] - b2[2] * b3[1], b2[2] * b3[0] - b2[0] * b3[2], b2[0] * b3[1] - b2[1] * b3[0]];
    const R = [[b1[0], b2[0], b3[0]], [b1[1], b2[1], b3[1]], [b1[2], b2[2], b3[2]]];
    const qw = 0.5 * Math.sqrt(Math.max(0, 1 + R[0][0] + R[1][1] + R[2][2]));
    const qx = (R[2][1] - R[1][2]) / (4 * qw), qy = (R[0][2] - R[2][0]) / (4 * qw), qz = (R[1][0] - R[0][1]) / (4 * qw);
    const thrust = mass * tn;
    const w = Math.sqrt(thrust / (4 * kF));
    const rotors = [0, 1, 2, 3].map((r) => w * (1 + 0.01 * Math.sin(7 * t + r + i)));
    // Saturation on one vehicle for a moment, so "limits reached" has something to show.
    const cmd = rotors.map((r, q) => (i === 1 && t > 5 && t < 5.3 ? 2500 : r * (1 + 0.004 * Math.cos(5 * t + q))));
    const ex = 0.01 * Math.sin(1.7 * t + i), ey = 0.01 * Math.cos(1.3 * t), ez = wobble;
    const perr = Math.hypot(ex, ey, ez) + (i === 2 && t > 10 && t < 10.5 ? 0.15 * Math.sin(((t - 10) / 0.5) * Math.PI) : 0);
    const row = [t, x, y, z, vx, vy, vz, qw, qx, qy, qz,
      0.1 * Math.sin(t + i), 0.1 * Math.cos(t), omega, thrust, 1e-5 * Math.sin(t), 1e-5 * Math.cos(t), 0,
      ...rotors, ...cmd, x - ex, y - ey, z - ez, 0, perr, 0.02 + 0.01 * Math.sin(2 * t + i), 40 - 30 * Math.abs(Math.sin(0.2 * t + i))];
    buf += row.map(f).join(',') + '\n';
    if (buf.length > 1 << 20) {
      if (!out.write(buf)) await once(out, 'drain');
      buf = '';
    }
  }
  out.end(buf);
  await once(out, 'finish');
}

await Promise.all(names.map((_, i) => writeLog(i)));

const T = (samples - 1) / rate;
const summary = {
  kind: 'run',
  scenario: 'synthetic-circles',
  title: `Synthetic run: ${vehicles} vehicles, ${T} s at ${rate} Hz`,
  passed: false,
  duration_s: T,
  vehicles: names.map((name, i) => ({
    name,
    preset: 'crazyflie',
    log: `${name}.csv`,
    metrics: { max_position_error_m: i === 2 ? 0.167 : 0.024, rms_position_error_m: 0.012, max_tilt_rad: 0.0627 },
    criteria: [{ name: 'max position error', value: i === 2 ? 0.167 : 0.024, limit: 0.1, comparison: '<=', unit: 'm', passed: i !== 2, series: 'position_error' }],
  })),
  criteria: [{ name: 'no vehicle diverged', value: 'none', passed: true }],
  phases: names.flatMap((name) => [
    { vehicle: name, name: 'takeoff', start: 0, end: Math.min(2, T) },
    { vehicle: name, name: 'tracking', start: Math.min(2, T), end: Math.min(T, 0.8 * T) },
    { vehicle: name, name: 'hover', start: Math.min(T, 0.8 * T), end: T },
  ]),
  contacts: [
    { time: Math.min(6, T / 2), vehicles: [names[0], names[Math.min(1, vehicles - 1)]], point: [1.25, 0.2, 1.1], normal: [1, 0, 0], impulse: [0.01, 0, 0], relative_speed: 2.0 },
    { time: Math.min(12, 0.9 * T), vehicles: [names[vehicles - 1], 'ground'], point: [2.5, 2.5, 0], normal: [0, 0, 1], impulse: [0, 0, 0.02], relative_speed: 0.4 },
  ],
};
writeFileSync(join(dir, 'summary.json'), JSON.stringify(summary, null, 2) + '\n');
const world = {
  bounds: { min: [-1.5, -1.5, 0], max: [4, 4, 2.5] },
  boxes: [{ name: 'pillar', min: [1.1, 1.1, 0], max: [1.4, 1.4, 2.0] }, { name: 'crate', min: [3.6, -1.2, 0], max: [3.9, -0.6, 0.5] }],
  polytopes: [{ name: 'wedge', normals: [[0, 0, -1], [-1, 0, 0], [0, -1, 0], [1, 1, 1]], offsets: [0, 1.0, -2.9, 2.9] }],
  windows: [{ name: 'gate', center: [2.5, 1.25, 1.2], normal: [0, 1, 0], long_axis: [1, 0, 0], long_side: 0.6, short_side: 0.3, thickness: 0.03, frame_width: 0.05 }],
};
writeFileSync(join(dir, 'world.json'), JSON.stringify(world, null, 2) + '\n');
console.log(`synthetic run: ${dir} (${vehicles} vehicles x ${samples} samples)`);
