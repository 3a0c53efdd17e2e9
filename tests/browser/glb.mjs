// A GLB reader for the tests, written from the glTF 2.0 specification (not vocalip's writer): the JSON chunk
// and the BIN chunk of a .glb/.vrm, and the writer of a GLB from them (to make test variants of a model).
export function readGlb(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (view.getUint32(0, true) !== 0x46546c67) throw new Error('not a GLB: bad magic');
  if (view.getUint32(4, true) !== 2) throw new Error('not GLB version 2');
  const length = view.getUint32(8, true);
  if (length !== bytes.byteLength) throw new Error(`GLB length ${length} != file size ${bytes.byteLength}`);
  let offset = 12, json = null, bin = null;
  while (offset < length) {
    const chunkLength = view.getUint32(offset, true), type = view.getUint32(offset + 4, true);
    const data = bytes.subarray(offset + 8, offset + 8 + chunkLength);
    if (chunkLength % 4 !== 0) throw new Error('chunk not padded to 4 bytes');
    if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(data));
    else if (type === 0x004e4942) bin = data;
    offset += 8 + chunkLength;
  }
  return { json, bin };
}

export function writeGlb(json, bin) {
  const encoder = new TextEncoder();
  let jsonBytes = encoder.encode(JSON.stringify(json));
  const jsonPadded = new Uint8Array(Math.ceil(jsonBytes.length / 4) * 4).fill(0x20);
  jsonPadded.set(jsonBytes);
  const binPadded = new Uint8Array(Math.ceil(bin.length / 4) * 4);
  binPadded.set(bin);
  const total = 12 + 8 + jsonPadded.length + 8 + binPadded.length;
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonPadded.length, true);
  view.setUint32(16, 0x4e4f534a, true);
  out.set(jsonPadded, 20);
  view.setUint32(20 + jsonPadded.length, binPadded.length, true);
  view.setUint32(24 + jsonPadded.length, 0x004e4942, true);
  out.set(binPadded, 28 + jsonPadded.length);
  return out;
}
