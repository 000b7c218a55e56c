"""Command line: one number without the pipeline.

    railhunt linear --case I --creep linear     hunting speed and Hopf frequency
    railhunt linear --case I --creep linear --model roll_shift=true   ... of a model variant
    railhunt calibrate                          the creep factor that puts Case I/linear at 377 km/h
    railhunt info                               version, model hash, cache location, config in use
    railhunt config [FILES...]                  the effective config of `snakemake --configfile FILES...`,
                                                with the file each value came from
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings

from . import __version__


def _say(message: str) -> None:
    """Progress of slow first-use steps (model generation, compilation), on stderr."""
    print(f"railhunt: {message}", file=sys.stderr, flush=True)


def _load_model(creep: str, options=None):
    """The compiled model of the variant ``options``: the pipeline's (results/<run>/model/) if one has the
    current hash, else the cache."""
    from . import paths
    from .model import load

    return load(creep, options=options, results=paths.RESULTS, say=_say)


def _config(args):
    from . import config

    return config.load(args.config, args.overlay or ())


def _add_config_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default=None, help="config file (default: config/config.yaml)")
    p.add_argument("--overlay", action="append", help="overlay merged on top of the config (repeatable)")
    p.add_argument("--model", action="append", metavar="SWITCH=VALUE",
                   help="model switch (config section `model`, e.g. roll_shift=true), repeatable")


def _apply_model_switches(cfg: dict, switches) -> dict:
    """``--model`` switches into the config's ``model`` section, validated by the config schema."""
    from . import config
    from .params import ConfigError

    for kv in switches or ():
        key, sep, val = kv.partition("=")
        if not sep:
            raise ConfigError(f"--model {kv!r}: expected SWITCH=VALUE")
        low = val.strip().lower()
        cfg["model"][key] = {"true": True, "false": False}.get(low, val.strip())
    return config.validate(cfg)


def cmd_linear(args) -> int:
    from . import api, linear, params

    cfg = _config(args)
    if args.case not in cfg["cases"]:
        raise params.ConfigError(f"--case {args.case!r}: not a case of the config (cases: {', '.join(cfg['cases'])})")
    for kv in args.set or ():
        # overrides go through the config schema, so they get the same range checks as the file
        key, _, val = kv.partition("=")
        try:
            value = float(val)
        except ValueError:
            raise params.ConfigError(f"--set {kv!r}: value {val!r} is not a number") from None
        try:
            api.set_parameter(cfg, args.case, key, value)
        except params.ConfigError as e:
            raise params.ConfigError(f"--set {kv!r}: {e}") from None
    cfg = _apply_model_switches(cfg, args.model)
    p = params.case_vector(cfg, args.case)
    grid = params.speed_grid(cfg["linear"]["rootlocus_kmh"])
    model = _load_model(args.creep, cfg["model"])
    res = linear.run_linear(model, p, grid, cfg["linear"])
    s = res["summary"]
    if args.json:
        print(json.dumps({"case": args.case, "creep": args.creep, "model_options": model.options.as_dict(), **s},
                         indent=2))
    else:
        variant = "" if model.options.is_default else f" (model variant {model.options.key()})"
        print(f"Case {args.case}, {args.creep} creep{variant}: hunting speed v_cr = {s['v_cr_kmh']:.2f} km/h, "
              f"Hopf frequency {s['f_hopf_hz']:.4f} Hz (omega = {s['omega_rad_s']:.4f} rad/s)")
        print(f"  shadow pair {s['shadow_pair'][0]:+.4f} {s['shadow_pair'][1]:+.4f}i 1/s, "
              f"kappa = {s['kappa'][0]:+.5f} {s['kappa'][1]:+.5f}i")
    return 0


def cmd_calibrate(args) -> int:
    from . import calibrate

    cfg = _apply_model_switches(_config(args), args.model)
    model = _load_model(cfg["calibration"]["creep"], cfg["model"])
    cal = calibrate.calibrate(model, cfg)
    print(f"k_creep = {cal.k_creep:.6f}: Case {cfg['calibration']['case']}, {cfg['calibration']['creep']} creep, "
          f"v_cr = {cal.v_cr_kmh:.3f} km/h (target {cal.target_kmh:.2f}), f_hopf = {cal.f_hopf_hz:.4f} Hz")
    return 0


def cmd_info(args) -> int:
    from . import paths
    from .model import compiled
    from .model.codegen import model_hash

    from .model.options import ModelOptions

    cfg = _apply_model_switches(_config(args), args.model)
    options = ModelOptions.from_config(cfg["model"])
    print(f"railhunt {__version__}")
    print(f"model variant: {options.key()}")
    for creep in ("linear", "heuristic"):
        found = compiled.pipeline_model_dir(creep, paths.RESULTS, options)
        print(f"model hash ({creep} creep): {model_hash(creep, options)}; "
              + (f"pipeline's generated model: {found}" if found else "no pipeline run has it (the cache is used)"))
    print(f"generated-code cache: {paths.cache_dir()}")
    print(f"config: {args.config or paths.DEFAULT_CONFIG}" + (f" + {', '.join(args.overlay)}" if args.overlay else ""))
    print(f"run: {cfg['run']}, cases: {', '.join(cfg['analysis']['cases'])}, "
          f"creep laws: {', '.join(cfg['analysis']['creep_laws'])}")
    if args.full:
        print(json.dumps(cfg, indent=2, default=str))
    return 0


def cmd_config(args) -> int:
    from . import config

    lay = config.layered(args.files, base=None if args.no_base else config.paths.DEFAULT_CONFIG)
    print(f"# {lay.header()}")
    print("\n".join(lay.lines(only_overlaid=args.overlaid)))
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="railhunt",
                                 description="Nonlinear hunting of a 31-DOF dual-bogie railway vehicle.")
    ap.add_argument("--version", action="version", version=f"railhunt {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)

    p = sub.add_parser("linear", help="hunting (linear critical) speed and Hopf frequency of one case")
    p.add_argument("--case", required=True, help="case name from the config (I or II)")
    p.add_argument("--creep", required=True, choices=["linear", "heuristic"], help="creep law")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a model parameter (SI), repeatable")
    p.add_argument("--json", action="store_true", help="print the full summary as JSON")
    _add_config_args(p)
    p.set_defaults(func=cmd_linear)

    p = sub.add_parser("calibrate", help="the creep factor k_creep that puts the calibration case at its target speed")
    _add_config_args(p)
    p.set_defaults(func=cmd_calibrate)

    p = sub.add_parser("info", help="version, model hash, generated-code cache, config in use")
    p.add_argument("--full", action="store_true", help="also print the whole validated config")
    _add_config_args(p)
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("config", help="the effective config of `snakemake --configfile FILES...` and the file each "
                                      "value came from (broken YAML: file, line and column)")
    p.add_argument("files", nargs="*", help="config files in the order given to snakemake --configfile: overlays "
                                            "on config/config.yaml; one with `complete: true` replaces what "
                                            "precedes it")
    p.add_argument("--overlaid", action="store_true", help="only the values not from a whole config or the schema")
    p.add_argument("--no-base", action="store_true", help="without config/config.yaml (snakemake "
                                                          "--replace-workflow-config): the first file must be whole")
    p.set_defaults(func=cmd_config)
    return ap


def main(argv=None) -> int:
    from .linear import ConvergenceError
    from .params import ConfigError

    args = build_parser().parse_args(argv)
    warnings.simplefilter("ignore", RuntimeWarning)
    try:
        return args.func(args)
    except ConfigError as e:
        msg = str(e)
        print(msg if msg.startswith("config error") else f"error: {msg}", file=sys.stderr)
        return 2
    except ConvergenceError as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    except BrokenPipeError:  # e.g. `railhunt linear ... | head -1`
        sys.stderr.close()
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
