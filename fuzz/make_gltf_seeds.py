#!/usr/bin/env python3
"""Seeds of gltf_fuzzer, made from the project's own test head (tools/make_vrm_head.cpp):

    fuzz/make_gltf_seeds.py build/examples/vocalip-head.vrm fuzz/corpus/gltf_fuzzer

The head as it is (VRM 1.0 expressions), as a VRM 0.x model (blend shape groups) and as a plain glTF with morph
names; each also in the harness's framed form (JSON, a NUL, then the BIN chunk), whose mutations reach the JSON.
"""
import json
import struct
import sys


def chunks(glb):
    json_length = struct.unpack('<I', glb[12:16])[0]
    document = json.loads(glb[20:20 + json_length])
    bin_start = 20 + json_length
    bin_length = struct.unpack('<I', glb[bin_start:bin_start + 4])[0]
    return document, glb[bin_start + 8:bin_start + 8 + bin_length]


def glb(document, binary):
    text = json.dumps(document, separators=(',', ':')).encode()
    text += b' ' * (-len(text) % 4)
    binary += b'\0' * (-len(binary) % 4)
    body = struct.pack('<I', len(text)) + b'JSON' + text + struct.pack('<I', len(binary)) + b'BIN\0' + binary
    return b'glTF' + struct.pack('<II', 2, 12 + len(body)) + body


def main(head, folder):
    document, binary = chunks(open(head, 'rb').read())
    mouth = next(i for i, m in enumerate(document['meshes']) if m['name'] == 'Mouth')
    vowels = ['a', 'i', 'u', 'e', 'o']

    vrm0 = json.loads(json.dumps(document))
    del vrm0['extensions']
    vrm0['extensionsUsed'] = ['VRM']
    vrm0['extensions'] = {'VRM': {'blendShapeMaster': {'blendShapeGroups': [
        {'name': v.upper(), 'presetName': v, 'binds': [{'mesh': mouth, 'index': k, 'weight': 100}]}
        for k, v in enumerate(vowels)]}}}

    names = json.loads(json.dumps(document))
    del names['extensions']
    del names['extensionsUsed']
    names['meshes'][mouth]['extras'] = {'targetNames': ['A', 'I', 'U', 'E', 'O']}

    for name, doc in (('head_vrm1', document), ('head_vrm0', vrm0), ('head_morph_names', names)):
        open(f'{folder}/{name}.glb', 'wb').write(glb(doc, binary))
        open(f'{folder}/{name}.framed', 'wb').write(json.dumps(doc, separators=(',', ':')).encode() + b'\0' + binary)


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
