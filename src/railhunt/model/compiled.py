"""Load (generating on first use) the compiled right-hand side of the vehicle model.

Generated modules are cached by the model hash (:func:`codegen.model_hash`): a
change of the model source regenerates them; a parameter edit does not. The
cache directory is ``$RAILHUNT_CACHE`` or ``~/.cache/railhunt``. The pipeline's
``model`` stage installs a copy into ``results/<run>/model/<creep>/`` (:func:`install`: from the cache,
with its warm numba cache, when the cache holds the model hash) and later stages load from there. A model
variant (:class:`.options.ModelOptions`) is recorded in the manifest, so a stage loads whatever variant its
model stage built.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

from .. import __version__, paths
from ..io import atomic_path, atomic_write_text, exclusive
from . import codegen
from .bound import import_file
from .options import ModelOptions, as_options

MODULE_FILE = "generated_model.py"
MANIFEST_FILE = "manifest.json"


@dataclass(frozen=True)
class CompiledModel:
    """The compiled vehicle model for one creep law.

    Attributes ``rhs(x, c, V, out)`` and ``jac(x, c, V, out)`` are numba functions
    taking the coefficient vector ``c = prepare(p)``; they can be passed to other
    numba functions (the RK4 integrator). The methods below allocate and are for
    convenience outside hot loops.
    """

    creep: str
    model_hash: str
    module: ModuleType
    path: Path
    options: ModelOptions = ModelOptions()

    @property
    def rhs(self):
        return self.module.rhs

    @property
    def jac(self):
        return self.module.jac

    @property
    def prepare(self):
        return self.module.prepare

    def coefficients(self, p: np.ndarray) -> np.ndarray:
        return self.module.prepare(np.ascontiguousarray(p, dtype=np.float64))

    def f(self, x: np.ndarray, p: np.ndarray, V: float, c: np.ndarray | None = None) -> np.ndarray:
        """F(x; p, V) (allocating)."""
        c = self.coefficients(p) if c is None else c
        out = np.empty(x.shape[0])
        self.module.rhs(np.ascontiguousarray(x, dtype=np.float64), c, float(V), out)
        return out

    def warm_up(self) -> None:
        """Compile (or load from the numba cache) every generated function."""
        from .. import dofs
        from ..params import MODEL_PARAMS

        p = np.ones(len(MODEL_PARAMS))
        x = np.zeros(dofs.N_STATES)
        x[dofs.q_index("z_w11")] = -1e-4  # the other wheels unloaded: must give inf/nan, not raise
        self.f(x, p, 1.0)
        self.J(x, p, 1.0)

    def J(self, x: np.ndarray, p: np.ndarray, V: float, c: np.ndarray | None = None) -> np.ndarray:
        """dF/dx (allocating)."""
        c = self.coefficients(p) if c is None else c
        out = np.empty((x.shape[0], x.shape[0]))
        self.module.jac(np.ascontiguousarray(x, dtype=np.float64), c, float(V), out)
        return out


def generate(creep: str, directory: Path | str, options: ModelOptions | dict | None = None) -> Path:
    """Write the generated module and its manifest for ``creep`` (and a model variant) into ``directory``."""
    options = as_options(options)
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    src = codegen.generate_source(creep, options)
    atomic_write_text(directory / MODULE_FILE, src)
    manifest = {
        "creep": creep,
        "model_options": options.as_dict(),
        "model_hash": codegen.model_hash(creep, options),
        "generator_version": codegen.GENERATOR_VERSION,
        "railhunt_version": __version__,
        "module": MODULE_FILE,
    }
    atomic_write_text(directory / MANIFEST_FILE, json.dumps(manifest, indent=2) + "\n")
    return directory / MODULE_FILE


def install(creep: str, directory: Path | str, options: ModelOptions | dict | None = None, *, say=None) -> Path:
    """Put the compiled model of ``creep`` (and a variant) into ``directory``, taking it from the cache.

    The cache (:func:`railhunt.paths.cache_dir`) is keyed by the model hash, which covers the model source, so
    the symbolic derivation and the numba compilation run once per hash on a machine, not once per run
    directory. The module's numba cache files are copied beside it: numba (0.68) checks its cache index
    against a hash of the source file's content, so the copy loads without compiling.
    Every file is written through a temporary name; the manifest, which marks the directory complete,
    comes last. Returns the module's path.
    """
    options = as_options(options)
    cached = load(creep, options=options, say=say)  # generates and compiles into the cache on a miss
    directory = Path(directory)
    pycache = directory / "__pycache__"
    pycache.mkdir(parents=True, exist_ok=True)
    stem = Path(cached.module.__file__).stem
    for f in sorted((cached.path / "__pycache__").glob(f"{stem}.*")):
        if f.suffix in (".nbi", ".nbc"):
            with atomic_path(pycache / f.name) as tmp:
                shutil.copy2(f, tmp)
    with atomic_path(directory / MODULE_FILE) as tmp:
        shutil.copy2(cached.path / MODULE_FILE, tmp)
    with atomic_path(directory / MANIFEST_FILE) as tmp:
        shutil.copy2(cached.path / MANIFEST_FILE, tmp)
    return directory / MODULE_FILE


def pipeline_model_dir(creep: str, results: Path | str, options: ModelOptions | dict | None = None) -> Path | None:
    """The model stage's output of any run under ``results`` (``<run>/model/<creep>/`` or a variant's
    ``<run>/variants/model/<key>/<creep>/``) with the current model hash of the variant ``options``, or None.
    Its numba cache is warm, so loading from there skips generation and compilation."""
    mh = codegen.model_hash(creep, as_options(options))
    found = [*Path(results).glob(f"*/model/{creep}/{MANIFEST_FILE}"),
             *Path(results).glob(f"*/variants/model/*/{creep}/{MANIFEST_FILE}")]
    for m in sorted(found):
        try:
            manifest = json.loads(m.read_text())
        except (OSError, ValueError):
            continue
        if (manifest.get("model_hash") == mh and manifest.get("creep") == creep
                and (m.parent / manifest["module"]).exists()):
            return m.parent
    return None


def _numba_cache_warm(directory: Path, module: str) -> bool:
    """Whether numba has cache index files for ``module`` beside it (the default cache location)."""
    return any((directory / "__pycache__").glob(f"{Path(module).stem}.*.nbi"))


def load(creep: str, directory: Path | str | None = None, options: ModelOptions | dict | None = None, *,
         results: Path | str | None = None, say=None) -> CompiledModel:
    """The compiled model for ``creep`` ("linear" or "heuristic").

    With ``directory`` (the pipeline's model stage output), load from there and
    refuse a stale module; the variant is the one in its manifest (``options``, if
    given, must match it). Without, use the cache and generate on a miss. With
    ``results`` (a results root, e.g. :data:`railhunt.paths.RESULTS`) and no ``directory``,
    a pipeline run's generated model with the current hash is reused before the cache.
    ``say(message)`` is told what takes time (generation, compilation), e.g. to print it.
    """
    say = say or (lambda _msg: None)
    if directory is None and results is not None:
        directory = pipeline_model_dir(creep, results, options)
        if directory is not None:
            say(f"using the pipeline's generated {creep}-creep model in {directory} "
                f"(model hash {codegen.model_hash(creep, as_options(options))})")
    if directory is not None:
        return _load_from(creep, Path(directory), options, say)
    options = as_options(options)
    directory = paths.cache_dir() / f"model-{codegen.model_hash(creep, options)}" / creep
    # one process generates and compiles a cache entry; another that wants it meanwhile waits for it
    with exclusive(directory.parent / f"{creep}.lock"):
        if not (directory / MANIFEST_FILE).exists():
            say(f"generating the {creep}-creep model from its symbolic derivation (first use of model hash "
                f"{codegen.model_hash(creep, options)}; about 20 s) into {directory} ...")
            generate(creep, directory, options)
        return _load_from(creep, directory, options, say)


def _load_from(creep: str, directory: Path, options, say) -> CompiledModel:
    """The model generated in ``directory``, checked against its manifest; compiled on first use."""
    try:
        manifest = json.loads((directory / MANIFEST_FILE).read_text())
    except FileNotFoundError:
        raise FileNotFoundError(f"no generated model in {directory}: run the 'model' stage first") from None
    built = as_options(manifest.get("model_options"))
    if options is not None and as_options(options) != built:
        raise RuntimeError(f"generated model in {directory} is variant {built.key()}, not {as_options(options).key()}")
    options = built
    mh = codegen.model_hash(creep, options)
    if manifest.get("model_hash") != mh or manifest.get("creep") != creep:
        raise RuntimeError(
            f"generated model in {directory} is stale (hash {manifest.get('model_hash')}, "
            f"creep {manifest.get('creep')}; the source gives {mh}, {creep}): rerun the 'model' stage"
        )
    mod = import_file(directory / manifest["module"], f"railhunt_generated_{creep}_{mh}")
    model = CompiledModel(creep=creep, model_hash=mh, module=mod, path=directory, options=options)
    if not _numba_cache_warm(directory, manifest["module"]):
        say(f"compiling the {creep}-creep model with numba (first use only; cached in {directory / '__pycache__'}) ...")
        model.warm_up()
    return model
