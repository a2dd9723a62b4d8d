"""A policy as an ONNX file, run with onnxruntime: the guidance without torch.

``spacegnc policy export FILE --onnx OUT`` writes the actor of a policy file (the mean, before
the clip) as an ONNX graph ``observation (N, obs) float32 -> action (N, 7) float32`` (obs: 33,
40 with the failed-joint one-hot; torch's
exporter), with the policy's metadata in the model's ``metadata_props``::

    spacegnc.format  'spacegnc-policy-onnx/1'
    spacegnc.meta    canonical JSON of the source file's meta (its digest as 'source_digest')
    spacegnc.digest  'sha256:<hex>' of the serialised model without this entry

So an ONNX policy is checked as a torch one is: a damaged file is refused by its digest, and
the same metadata checks and fit to the task apply (:mod:`.policy_check`). Any ONNX consumer
(onnxruntime in C++, a flight target's inference engine) reads the graph and ignores the
metadata. Nothing here imports torch: the guidance node serving an ``.onnx`` file starts without
it (``benchmarks/guidance_startup.py`` measures how much sooner).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .policy_check import LoadedPolicy, check_meta, read_once_per_version

ONNX_FORMAT = 'spacegnc-policy-onnx/1'
INPUT, OUTPUT = 'observation', 'action'
FORMAT_KEY, META_KEY, DIGEST_KEY = 'spacegnc.format', 'spacegnc.meta', 'spacegnc.digest'


def onnx_digest(model: Any) -> str:
    """``sha256:<hex>`` of ``model`` (an ``onnx.ModelProto``) serialised without its
    ``spacegnc.digest`` entry (protobuf writes the fields of one message in a fixed order)."""
    unsealed = type(model)()
    unsealed.CopyFrom(model)
    props = [(p.key, p.value) for p in unsealed.metadata_props if p.key != DIGEST_KEY]
    del unsealed.metadata_props[:]
    for key, value in props:
        unsealed.metadata_props.add(key=key, value=value)
    return 'sha256:' + hashlib.sha256(unsealed.SerializeToString()).hexdigest()


def seal(model: Any, meta: dict[str, Any]) -> Any:
    """``model`` with the spacegnc entries of ``meta`` and its digest (in place, returned)."""
    meta = {('source_digest' if key == 'digest' else key): value for key, value in meta.items()}
    keep = [(p.key, p.value) for p in model.metadata_props
            if p.key not in (FORMAT_KEY, META_KEY, DIGEST_KEY)]
    del model.metadata_props[:]
    for key, value in keep + [(FORMAT_KEY, ONNX_FORMAT),
                              (META_KEY, json.dumps(meta, sort_keys=True,
                                                    separators=(',', ':'), default=repr))]:
        model.metadata_props.add(key=key, value=value)
    model.metadata_props.add(key=DIGEST_KEY, value=onnx_digest(model))
    return model


@dataclass(frozen=True)
class OnnxPolicy(LoadedPolicy):
    """A loaded ONNX policy: an onnxruntime session (CPU, one thread) and the file's meta."""

    session: Any

    def mean(self, observation: NDArray[np.float32]) -> NDArray[np.float32]:
        batch = np.asarray(observation, dtype=np.float32)[None]
        return self.session.run([OUTPUT], {INPUT: batch})[0][0]


@read_once_per_version
def load_onnx_policy(path: Path) -> OnnxPolicy:
    """Read and check an ONNX policy file; a bad one raises one ValueError naming what is
    wrong (``policy_file <path>: ...``), as :func:`.policy.load_policy` does."""
    import onnx
    import onnxruntime as ort

    where = f'policy_file {path}'
    try:
        model = onnx.load_model(str(path))
    except Exception as exc:   # protobuf's DecodeError, onnx's own checks
        raise ValueError(f'{where}: not an ONNX model ({type(exc).__name__})') from None
    props = {p.key: p.value for p in model.metadata_props}
    if props.get(FORMAT_KEY) != ONNX_FORMAT:
        raise ValueError(f'{where}: metadata {FORMAT_KEY} is not {ONNX_FORMAT!r} (an ONNX '
                         'model not written by spacegnc policy export)')
    if props.get(DIGEST_KEY) != onnx_digest(model):
        raise ValueError(f'{where}: metadata {DIGEST_KEY} does not match the model (the file '
                         'is damaged or was edited)')
    try:
        meta = json.loads(props.get(META_KEY, ''))
    except json.JSONDecodeError:
        raise ValueError(f'{where}: metadata {META_KEY} is not JSON') from None
    if not isinstance(meta, dict):
        raise ValueError(f'{where}: metadata {META_KEY} is not a JSON object')
    check_meta(where, meta)
    options = ort.SessionOptions()
    options.intra_op_num_threads = options.inter_op_num_threads = 1
    try:
        session = ort.InferenceSession(model.SerializeToString(), options,
                                       providers=['CPUExecutionProvider'])
    except Exception as exc:   # onnxruntime's Fail / InvalidGraph
        raise ValueError(f'{where}: onnxruntime cannot load it ({str(exc).splitlines()[0]})'
                         ) from None
    inputs, outputs = session.get_inputs(), session.get_outputs()
    if [i.name for i in inputs] != [INPUT] or [o.name for o in outputs] != [OUTPUT]:
        raise ValueError(f'{where}: the graph must map one input {INPUT!r} to one output '
                         f'{OUTPUT!r}, it has {[i.name for i in inputs]} -> '
                         f'{[o.name for o in outputs]}')
    for name, shape, size in ((INPUT, inputs[0].shape, meta['observation_size']),
                              (OUTPUT, outputs[0].shape, meta['action_size'])):
        if len(shape) != 2 or shape[1] != size:
            raise ValueError(f'{where}: graph {name} has shape {shape}, meta says (N, {size})')
    return OnnxPolicy(meta=meta, path=path, session=session)
