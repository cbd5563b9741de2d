// How the panel and the latency plot write a number: fixed digits, and a dash for a figure
// the stream did not give (absent, null or not finite) rather than "NaN" or "undefined".
export const formatNumber = (x, digits = 2) =>
  (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(digits) : '–');
