// The adversarial request corpus of tests/node/parity.test.mjs: raw lines
// (Buffers, some not UTF-8), how many must plan and how many must fail.
// Deterministic: a seeded generator for the valid goals.

const I = [1, 0, 0, 0];
const Q = [0.7071067811865476, 0, 0, 0.7071067811865476];
const base = { start: { position: [0, 0], orientation: I }, goal: { position: [2, 1], orientation: Q } };
const enc = (v) => Buffer.from(typeof v === 'string' ? v : JSON.stringify(v), 'utf8');
const nest = (n, leaf = '0') => '['.repeat(n) + leaf + ']'.repeat(n);
const raw = (obj, extra) => JSON.stringify(obj).slice(0, -1) + ',' + extra + '}';

function* seeded(seed) {
  let x = BigInt(seed);
  const M = (1n << 64n) - 1n;
  for (;;) {
    x = (x + 0x9e3779b97f4a7c15n) & M;
    let z = x;
    z = ((z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n) & M;
    z = ((z ^ (z >> 27n)) * 0x94d049bb133111ebn) & M;
    yield Number((z ^ (z >> 31n)) >> 11n) / 2 ** 53;
  }
}

function quaternion(rand) {
  const [u1, u2, u3] = [rand(), rand(), rand()];
  const a = Math.sqrt(1 - u1), b = Math.sqrt(u1);
  return [b * Math.cos(2 * Math.PI * u3), a * Math.sin(2 * Math.PI * u2), a * Math.cos(2 * Math.PI * u2), b * Math.sin(2 * Math.PI * u3)];
}

export function corpus() {
  const good = [];
  const bad = [];
  const g = seeded(42);
  const rand = () => g.next().value;
  // Valid: random goals, options, radii, bodies, near-tip body starts.
  for (let i = 0; i < 60; i++) {
    good.push(enc({ ...base, goal: { position: [10 * rand() - 5, 10 * rand() - 5], orientation: quaternion(rand) }, id: i }));
  }
  for (const extra of [
    { segments: 5 }, { segments: 7 }, { segments: 9 }, { segments: 7.0 }, { timing: 'length' }, { timing: 'equal' },
    { planner: 'auto' }, { planner: 'alternating' }, { seed: 12345 }, { seed: 2 ** 53 - 1 }, { tolerance: 1e-6 },
    { tolerance: 0.01 }, { max_iterations: 10 }, { radius: 0.25 }, { radius: null }, { id: null }, { id: { a: [1, 2.5, 'é', null, true] } },
    { id: nest(15) }, { id: '😀 snowman ☃' }, { shape: { kind: 'sphere', radius: 1 } }, { radius: 1, shape: { kind: 'sphere', radius: 1 } },
  ]) {
    good.push(enc({ ...base, ...extra }));
  }
  // Every planner on random goals: the same bits native and in wasm.
  for (const planner of ['shortest', 'straight', 'li-canny']) {
    for (let i = 0; i < 12; i++) {
      const goal = { position: [10 * rand() - 5, 10 * rand() - 5], orientation: quaternion(rand) };
      good.push(enc({ ...base, goal, planner, id: `${planner}-${i}` }));
    }
  }
  // Scenes: the same plans, refusals and echoes native and in wasm.
  const posts = { workspace: { kind: 'box', min: [-5, -4], max: [5, 4] }, obstacles: [{ kind: 'disc', center: [1, 0.5], radius: 0.4 }, { kind: 'polygon', points: [[-2, 1], [-1, 1], [-1, 3]] }] };
  for (let i = 0; i < 6; i++) {
    const goal = { position: [3 + rand(), 2 * rand() - 1], orientation: quaternion(rand) };
    good.push(enc({ ...base, start: { position: [-3, -1], orientation: I }, goal, ...posts, id: `scene-${i}` }));
  }
  good.push(enc({ ...base, workspace: { kind: 'disc', center: [0, 0], radius: 3 }, margin: 0.5, planner: 'shortest' }));
  good.push(enc({ ...base, goal: { position: [0, 0], orientation: Q }, workspace: { kind: 'box', min: [-1.2, -1.2], max: [1.2, 1.2] } }));
  good.push(enc({ ...base, goal: { position: [120, -40], orientation: Q }, planner: 'shortest' }));
  good.push(enc({ ...base, goal: { position: [3e-7, 1e-7], orientation: I }, planner: 'shortest' }));
  good.push(enc(raw(base, `"id":${nest(15)}`)));
  for (const r of [1e-6, 1e6, 1e-12, 1e12]) {
    good.push(enc({ start: { position: [0, 0], orientation: I }, goal: { position: [2 * r, -r], orientation: Q }, radius: r }));
  }
  const bodies = [
    { kind: 'spheroid', equatorial: 1, polar: 2 }, { kind: 'spheroid', equatorial: 1, polar: 0.5 },
    { kind: 'egg', equatorial: 1, polar: 1.3, taper: 0.2 }, { kind: 'egg', equatorial: 1, polar: 0.5, taper: 0.45 },
    { kind: 'profile', radii: [1, 1.02, 1.06, 1.1, 1.12, 1.1, 1.06, 1.02, 1] },
  ];
  for (const shape of bodies) {
    for (let i = 0; i < 4; i++) {
      good.push(enc({ shape, start: { position: [0, 0], orientation: quaternion(rand) }, goal: { position: [6 * rand() - 3, 6 * rand() - 3], orientation: quaternion(rand) } }));
    }
    for (const e of [0, 1e-12, 5e-10, 2e-9, 1e-7]) {
      good.push(enc({ shape, start: { position: [0, 0], orientation: [-e, 1, 0, 0] }, goal: { position: [3, 0], orientation: I } }));
    }
  }
  // Invalid, one reason each.
  const withGoal = (goal) => ({ ...base, goal });
  const cases = [
    raw(base, `"id":${nest(20000)}`), raw(base, `"id":${nest(17)}`), raw(base, `"id":${nest(70)}`), raw(base, `"id":${nest(5000)}`),
    JSON.stringify({ ...base, id: 'x'.repeat(4100) }),
    JSON.stringify(withGoal({ position: [2, 1, 7], orientation: Q })), JSON.stringify(withGoal({ position: [2, 1], orientation: [...Q, 9] })),
    JSON.stringify(withGoal({ position: [2, 1, 'x'], orientation: Q })), JSON.stringify(withGoal({ position: [2, 1, {}], orientation: Q })),
    JSON.stringify(withGoal({ position: [2], orientation: Q })), JSON.stringify(withGoal({ position: [], orientation: Q })),
    JSON.stringify(withGoal({ position: 'here', orientation: Q })), JSON.stringify(withGoal({ position: [2, 1], orientation: [2, 0, 0, 0] })),
    JSON.stringify(withGoal({ position: [2, 1], orientation: [1e-300, 0, 0, 0] })), JSON.stringify(withGoal({ position: [2, 1], orientation: [0, 0, 0, 0] })),
    JSON.stringify(withGoal({ position: [100001, 0], orientation: Q })), JSON.stringify(withGoal({ position: [1e7, 0], orientation: Q })),
    JSON.stringify(withGoal({ position: [2, 1], orientation: Q, extra: 1 })), JSON.stringify(withGoal({ position: [2, 1] })),
    JSON.stringify({ start: base.start }), JSON.stringify({ goal: base.goal }), JSON.stringify({}), 'null', '7', '"request"', 'true', '[]',
    JSON.stringify([base.start, base.goal]), JSON.stringify({ start: [[0, 0], I], goal: [[2, 1], Q] }),
    raw(base, '"planner":"auto","planner":"alternating"'), raw(base, '"id":1,"id":2'), raw(base, '"goal":{"position":[2,1],"orientation":[1,0,0,0]}'),
    raw(base, '"id":1e400'), raw(base, '"radius":1e400'), raw(base, '"id":"\\ud800"'), raw(base, '"id":"\\udc00x"'), raw(base, '"id":"\\u00"'),
    raw(base, '"seed":18446744073709551615'), raw(base, '"seed":9007199254740992'), raw(base, '"seed":-1'), raw(base, '"seed":1.5'), raw(base, '"seed":"1"'),
    raw(base, '"segments":7.5'), raw(base, '"segments":4'), raw(base, '"segments":11'), raw(base, '"segments":"7"'), raw(base, '"segments":-7'),
    raw(base, '"segments":1e20'), raw(base, '"segments":true'), raw(base, '"segments":[7]'),
    raw(base, '"planner":"fast"'), raw(base, '"planner":3'), raw(base, '"planner":""'), raw(base, '"timing":"slow"'), raw(base, '"timing":null,"colour":1'),
    raw(base, '"tolerance":1e-14'), raw(base, '"tolerance":0.5'), raw(base, '"tolerance":-1'), raw(base, '"tolerance":"tight"'),
    raw(base, '"max_iterations":0'), raw(base, '"max_iterations":5'), raw(base, '"max_iterations":20000'), raw(base, '"max_iterations":2.5'),
    raw(base, '"radius":0'), raw(base, '"radius":-1'), raw(base, '"radius":1e308'), raw(base, '"radius":5e-324'), raw(base, '"radius":"1"'),
    raw(base, '"radius":2,"shape":{"kind":"sphere","radius":1}'), raw(base, '"radius":1,"shape":{"kind":"spheroid","equatorial":1,"polar":2}'),
    raw(base, '"shape":{"kind":"torus"}'), raw(base, '"shape":{"radius":1}'), raw(base, '"shape":"sphere"'), raw(base, '"shape":{"kind":"sphere"}'),
    raw(base, '"shape":{"kind":"sphere","radius":1,"polar":2}'), raw(base, '"shape":{"kind":"spheroid","equatorial":1,"polar":2,"foo":1}'),
    raw(base, '"shape":{"kind":"spheroid","equatorial":1,"polar":0.01}'), raw(base, '"shape":{"kind":"spheroid","equatorial":-1,"polar":1}'),
    raw(base, '"shape":{"kind":"egg","equatorial":1,"polar":1,"taper":0.9}'), raw(base, '"shape":{"kind":"cylinder","radius":1,"height":2}'),
    raw(base, '"shape":{"kind":"cone","radius":1,"height":2}'), raw(base, '"shape":{"kind":"profile","radii":[1,1]}'),
    raw(base, '"shape":{"kind":"profile","radii":[1,1,1,0.6,1,1,1]}'), raw(base, `"shape":{"kind":"profile","radii":[${Array(300).fill(1)}]}`),
    raw(base, '"shape":{"kind":"profile","radii":[1,"x",1]}'),
    `[${Array(5000).fill(0)}]`, raw(base, `"id":[${Array(5000).fill(0)}]`), raw(base, `"id":{${Array.from({ length: 5000 }, (_, i) => `"k${i}":0`)}}`),
    '{"start":', '{"start":{"position":[0,0]', '{]', '{"a":1} trailing', '{"a":1}{"b":2}', "{'start':1}", '{"start":NaN}', '{"start":Infinity}',
    '{"a":01}', '{"a":1.}', '{"a":.5}', '{"a":+1}', '{"a":"\\x41"}', '{"a":"tab\there"}', '{"a":tru}', '\u0000',
  ];
  for (const c of cases) bad.push(enc(c));
  // Scenes refused (with a reason) or invalid (naming the field).
  bad.push(enc({ ...base, obstacles: [{ kind: 'disc', center: [2, 1], radius: 0.3 }] }));
  bad.push(enc({ ...base, obstacles: [{ kind: 'polygon', points: [[-1, -9], [-0.8, -9], [-0.8, 9], [-1, 9]] }], workspace: { kind: 'box', min: [-4, -4], max: [4, 4] } }));
  bad.push(enc({ ...base, obstacles: [{ kind: 'polygon', points: [[5, 5], [6, 6], [6, 5], [5, 6]] }] }));
  bad.push(enc({ ...base, workspace: { kind: 'box', min: [0, 0], max: [0, 1] } }));
  bad.push(enc({ ...base, obstacles: [], segments: 7 }));
  // Bytes that are not UTF-8, and a lone surrogate written raw (CESU-8).
  bad.push(Buffer.from([0x7b, 0xff, 0x7d]));
  bad.push(Buffer.concat([enc(raw(base, '"id":"')), Buffer.from([0xed, 0xa0, 0x80]), enc('"}')]));
  bad.push(Buffer.concat([enc(raw(base, '"id":"')), Buffer.from([0xc3]), enc('"}')]));
  // A line over 1 MiB.
  bad.push(enc(JSON.stringify({ ...base, id: 'x'.repeat((1 << 20) + 10) })));
  // Interleave, so that good lines after bad ones are still planned.
  const lines = [];
  const n = Math.max(good.length, bad.length);
  for (let i = 0; i < n; i++) {
    if (i < bad.length) lines.push(bad[i]);
    if (i < good.length) lines.push(good[i]);
  }
  return { lines, expectErrors: bad.length, expectPlans: good.length };
}
