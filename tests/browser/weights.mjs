// Reading vocalip's JSON animation in the browser tests: the weight of a target at any time (linear between
// frames, as the exporters sample it), and frames where the mouth should be open or closed.
export const presetOf = { a: 'aa', i: 'ih', u: 'ou', e: 'ee', o: 'oh' };

export function jsonWeightAt(animation, target, t) {
  const weights = animation.weights[target];
  const position = Math.min(Math.max(t * animation.fps, 0), weights.length - 1);
  const i = Math.min(Math.floor(position), weights.length - 1);
  const j = Math.min(i + 1, weights.length - 1);
  return weights[i] + (position - i) * (weights[j] - weights[i]);
}

// Frame times, strongest first, where some vowel weight is above 0.6.
export function vowelTimes(animation) {
  const frames = animation.weights.a.map((_, k) => ({
    t: k / animation.fps,
    w: Math.max(...Object.keys(presetOf).map((target) => animation.weights[target][k])),
  }));
  return frames.filter((f) => f.w > 0.6).sort((x, y) => y.w - x.w).map((f) => f.t);
}

// The quietest frame time of the longest pause between words (not the silence before the first word or after
// the last): where the mouth should be closed.
export function pauseTime(animation) {
  const interior = animation.phonemes.filter((p, n) => p.group === 'sil' && n > 0 && n < animation.phonemes.length - 1);
  if (!interior.length) return undefined;
  const longest = interior.reduce((x, y) => (y.end - y.start > x.end - x.start ? y : x));
  let best;
  for (let k = Math.ceil(longest.start * animation.fps); k / animation.fps <= longest.end && k < animation.weights.a.length; ++k) {
    const w = Math.max(...Object.keys(presetOf).map((target) => animation.weights[target][k]));
    if (best === undefined || w < best.w) best = { t: k / animation.fps, w };
  }
  return best?.t;
}
