// The crate's seeded goal generators (src/goals.rs), in JS, so that the
// wasm benches plan the same goals as `plateball bench`.

/** SplitMix64, as in the crate: doubles in [0, 1) from the top 53 bits. */
export function splitmix64(s) {
  let state = BigInt.asUintN(64, s);
  return () => {
    state = BigInt.asUintN(64, state + 0x9e3779b97f4a7c15n);
    let z = state;
    z = BigInt.asUintN(64, (z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n);
    z = BigInt.asUintN(64, (z ^ (z >> 27n)) * 0x94d049bb133111ebn);
    z ^= z >> 31n;
    return Number(z >> 11n) / 2 ** 53;
  };
}

/**
 * Shoemake (1992), "Uniform random rotations": a uniform unit quaternion
 * from three uniform numbers. Returned as [w, x, y, z].
 */
export function uniformQuaternion(rand) {
  const u1 = rand(), u2 = rand(), u3 = rand();
  const a = Math.sqrt(1 - u1), b = Math.sqrt(u1);
  const t2 = 2 * Math.PI * u2, t3 = 2 * Math.PI * u3;
  return [b * Math.cos(t3), a * Math.sin(t2), a * Math.cos(t2), b * Math.sin(t3)];
}

/** Same percentile rule as `plateball bench`: the sample at round((n-1)·q). */
export function percentile(sorted, q) {
  return sorted[Math.round((sorted.length - 1) * q)];
}
