"""Builds the vendor-style fixtures with pythonfmu into a folder under target/ (never committed):

    .venv/bin/python fmu-test/vendor_plants/build.py [OUT]     (default: target/vendor-plants/build)

OUT/fmus/NAME.fmu for every FMU here (VendorCylinder.fmu, the README's first plant, among them), and for every system folder here (valve_cylinder/, motor/, loaded_motor/,
resonant_axis/) OUT/NAME/ (SystemStructure.ssd, its .ssv files and resources/*.fmu) and OUT/NAME.ssp, the same
as an archive. OUT/NAME/ for every wrapper here (valve_cylinder_loop/: the user's system as one
component beside the controller and the amplifier, see its SystemStructure.ssd), with the system's
archive and the project's FMUs (target/fmu/, `cargo xtask fmu`) in resources/, and OUT/NAME.ssp.
Tests import `build_fmu`, `build_system` and `build_wrapper`.
"""
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
# The helper modules every FMU script imports; some import one more.
HELPERS = ("declared.py", "hydraulics.py")
EXTRA = {"ValveCylinderAxis.py": ("LoadCylinder.py",), "VendorCylinder.py": ("bounded.py",),
         "VendorDrive.py": ("bounded.py",)}
SYSTEMS = {
    "valve_cylinder": ("CoilStimulus.py", "TwoCoilValve.py", "LoadCylinder.py"),
    "motor": ("MotorElectrical.py", "MotorMechanical.py"),
    "loaded_motor": ("LoadTorque.py", "MotorElectrical.py", "MotorMechanical.py"),
    "resonant_axis": ("TwoCoilValve.py", "LoadCylinder.py"),
}
# A wrapper: (the system it holds unchanged, the project's FMUs it names).
WRAPPERS = {"valve_cylinder_loop": ("valve_cylinder", ("tsmcspo.fmu", "valve_amplifier.fmu"))}


def default_out():
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "vendor-plants" / "build"


def build_fmu(script, out):
    """pythonfmu-builds HERE/script into out/; returns the .fmu's path."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = [str(HERE / f) for f in HELPERS + EXTRA.get(script, ())]
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(HERE / script), *files,
                    "-d", str(out)], check=True, stdout=subprocess.DEVNULL)
    return out / script.replace(".py", ".fmu")


def fresh_folder(name, out):
    """out/name/ emptied, with HERE/name's SystemStructure.ssd and an empty resources/;
    returns (folder, resources)."""
    folder = out / name
    if folder.exists():
        shutil.rmtree(folder)
    resources = folder / "resources"
    resources.mkdir(parents=True)
    shutil.copy(HERE / name / "SystemStructure.ssd", folder / "SystemStructure.ssd")
    return folder, resources


def build_system(name, out):
    """The system folder out/name/ and the archive out/name.ssp; returns (folder, archive)."""
    out = Path(out)
    folder, resources = fresh_folder(name, out)
    for ssv in sorted((HERE / name).glob("*.ssv")):
        shutil.copy(ssv, resources / ssv.name)
    for script in SYSTEMS[name]:
        build_fmu(script, resources)
    archive = out / f"{name}.ssp"
    pack(folder, archive)
    return folder, archive


def pack(folder, archive):
    with zipfile.ZipFile(archive, "w", zipfile.ZIP_DEFLATED) as z:
        for path in sorted(p for p in folder.rglob("*") if p.is_file()):
            z.write(path, path.relative_to(folder).as_posix())


def build_wrapper(name, out, fmu_dir=None):
    """The wrapper folder out/name/ (its SSD; resources/: the system's .ssp as build_system packs
    it, and the project's FMUs from fmu_dir, default target/fmu) and out/name.ssp; returns
    (folder, archive)."""
    out = Path(out)
    system, fmus = WRAPPERS[name]
    fmu_dir = Path(fmu_dir) if fmu_dir else default_out().parent.parent / "fmu"
    folder, resources = fresh_folder(name, out)
    _, system_archive = build_system(system, out)
    shutil.copy(system_archive, resources / system_archive.name)
    for fmu in fmus:
        shutil.copy(fmu_dir / fmu, resources / fmu)
    archive = out / f"{name}.ssp"
    pack(folder, archive)
    return folder, archive


def main(argv):
    out = Path(argv[1]) if len(argv) > 1 else default_out()
    singles = {"ValveCylinderAxis.py", "VendorCylinder.py", "VendorDrive.py"}
    scripts = sorted({s for group in SYSTEMS.values() for s in group} | singles)
    for script in scripts:
        print(build_fmu(script, out / "fmus"))
    for name in SYSTEMS:
        print(*build_system(name, out))
    for name in WRAPPERS:
        print(*build_wrapper(name, out))


if __name__ == "__main__":
    main(sys.argv)
