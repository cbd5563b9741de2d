// Checks of what the server's /stream sends, pure functions of a message: the page draws only
// what passes them, and reports the rest as protocol errors (the server is a separate program,
// possibly of another version).

// True when a is an array of n finite numbers.
export function isFiniteArray(a, n) {
  if (!Array.isArray(a) || a.length !== n) return false;
  for (let i = 0; i < n; ++i) {
    if (typeof a[i] !== 'number' || !Number.isFinite(a[i])) return false;
  }
  return true;
}

// The shape of a flat array of numbers: 'ok' (n finite numbers), 'null' (n entries, some null:
// the server writes a number that is not finite as null) or 'bad'. A 'null' array is a tick
// that cannot be drawn, not a fault of the server.
export function numberArrayShape(a, n) {
  if (!Array.isArray(a) || a.length !== n) return 'bad';
  let nulls = false;
  for (let i = 0; i < n; ++i) {
    const x = a[i];
    if (x === null) nulls = true;
    else if (typeof x !== 'number' || !Number.isFinite(x)) return 'bad';
  }
  return nulls ? 'null' : 'ok';
}

// What is wrong with a hello (its joint names, their parents, the device names), as a list of
// problems; empty when the scene can be built from it.
export function checkHello(h) {
  const problems = [];
  if (!Array.isArray(h.joints) || h.joints.length === 0) problems.push('joints missing');
  if (!Array.isArray(h.parents) || !h.joints || h.parents.length !== h.joints.length) {
    problems.push('parents do not match joints');
  } else {
    h.parents.forEach((p, i) => {
      if (!Number.isInteger(p) || p >= i || p < -1 || (p === -1) !== (i === 0)) {
        problems.push(`parent of joint ${i} is ${p}`);
      }
    });
  }
  if (!Array.isArray(h.devices)) problems.push('devices missing');
  return problems;
}
