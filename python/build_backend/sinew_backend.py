"""PEP 517 build backend of the `sinew` Python package.

CMake (the project's own build, CMakeLists.txt) compiles the library and the extension
sinew._sinew for the interpreter running the build; this module packs <build>/python/sinew/
into a wheel. It uses only the standard library, so pyproject.toml's build-system.requires is
empty and `pip install .` needs nothing from a package index.

Config settings (pip install . --config-settings KEY=VALUE):
    build-dir   a CMake build folder to use and keep (default: a temporary one, removed
                after the build), so a second install only recompiles what changed
    cmake-args  extra arguments for the CMake configure step, space-separated
"""

import base64
import hashlib
import io
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tempfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
NAME = "sinew"


def _pyproject():
    """The [project] table of pyproject.toml."""
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        try:
            import tomli as tomllib
        except ImportError as error:
            raise RuntimeError("building sinew with Python < 3.11 needs tomli") from error
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["project"]


def _version():
    """The version CMake's project() declares, the one source of truth."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    match = re.search(r"project\(\s*sinew\s+VERSION\s+([0-9][0-9.]*)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt: no project(sinew VERSION ...) found")
    return match.group(1)


def _metadata():
    """Core metadata (METADATA / PKG-INFO) text from pyproject.toml."""
    project = _pyproject()
    lines = ["Metadata-Version: 2.1", f"Name: {NAME}", f"Version: {_version()}",
             f"Summary: {project.get('description', '')}"]
    if "requires-python" in project:
        lines.append(f"Requires-Python: {project['requires-python']}")
    lines += [f"Requires-Dist: {d}" for d in project.get("dependencies", [])]
    for extra, requirements in project.get("optional-dependencies", {}).items():
        lines.append(f"Provides-Extra: {extra}")
        lines += [f'Requires-Dist: {r}; extra == "{extra}"' for r in requirements]
    readme = project.get("readme")
    body = ""
    if readme:
        lines.append("Description-Content-Type: text/markdown")
        body = "\n" + (ROOT / readme).read_text(encoding="utf-8")
    return "\n".join(lines) + "\n" + body


def _tag():
    """The wheel tag of the running interpreter, e.g. cp311-cp311-linux_x86_64."""
    implementation = {"cpython": "cp", "pypy": "pp"}.get(sys.implementation.name, "py")
    python = f"{implementation}{sys.version_info.major}{sys.version_info.minor}"
    platform = re.sub(r"[-.]", "_", sysconfig.get_platform())
    return f"{python}-{python}-{platform}"


def _wheel_text():
    return f"Wheel-Version: 1.0\nGenerator: sinew_backend\nRoot-Is-Purelib: false\nTag: {_tag()}\n"


def _dist_info():
    return f"{NAME}-{_version()}.dist-info"


def _record_line(path, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{path},sha256={digest},{len(data)}"


def _build_extension(build_dir, extra_cmake_args):
    """Configures and builds the extension in build_dir; returns <build_dir>/python/sinew."""
    configure = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                 "-DSINEW_BUILD_TESTS=OFF", "-DSINEW_BUILD_BENCHMARKS=OFF", "-DSINEW_BUILD_APP=OFF",
                 "-DSINEW_BUILD_PYTHON=ON", "-DSINEW_PYTHON_LINK_BUILD_TREE=OFF",
                 f"-DPython3_EXECUTABLE={sys.executable}"]
    if shutil.which("ninja") and not (pathlib.Path(build_dir) / "CMakeCache.txt").exists():
        configure += ["-G", "Ninja"]
    configure += extra_cmake_args
    subprocess.run(configure, check=True)
    if hasattr(os, "sched_getaffinity"):
        jobs = str(len(os.sched_getaffinity(0)))
    else:
        jobs = str(os.cpu_count() or 2)
    subprocess.run(["cmake", "--build", str(build_dir), "--target", "_sinew",
                    "sinew_python_package", "-j", jobs], check=True)
    package = pathlib.Path(build_dir) / "python" / NAME
    if not list(package.glob("_sinew.*")):
        raise RuntimeError(
            f"the extension was not built: CMake did not find pybind11 and the headers of "
            f"{sys.executable} (Debian packages pybind11-dev, python3-dev); see its warning above")
    return package


def get_requires_for_build_wheel(config_settings=None):
    """Nothing beyond the standard library (PEP 517)."""
    return []


def get_requires_for_build_sdist(config_settings=None):
    """Nothing beyond the standard library (PEP 517)."""
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    """Writes the .dist-info folder without building (PEP 517)."""
    folder = pathlib.Path(metadata_directory) / _dist_info()
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "METADATA").write_text(_metadata(), encoding="utf-8")
    (folder / "WHEEL").write_text(_wheel_text(), encoding="utf-8")
    return folder.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    """Builds the extension with CMake and packs the package into a wheel (PEP 517)."""
    settings = config_settings or {}
    kept = settings.get("build-dir")
    if kept:
        build_dir = pathlib.Path(kept).resolve()
    else:
        build_dir = pathlib.Path(tempfile.mkdtemp(prefix="sinew-wheel-"))
    try:
        package = _build_extension(build_dir, shlex.split(settings.get("cmake-args", "")))
        wheel_name = f"{NAME}-{_version()}-{_tag()}.whl"
        dist_info = _dist_info()
        records = []
        wheel_path = pathlib.Path(wheel_directory) / wheel_name
        with zipfile.ZipFile(wheel_path, "w", zipfile.ZIP_DEFLATED) as wheel:
            def add(path, data):
                wheel.writestr(path, data)
                records.append(_record_line(path, data))

            for file in sorted(package.iterdir()):
                if file.is_file():
                    add(f"{NAME}/{file.name}", file.read_bytes())
            add(f"{dist_info}/METADATA", _metadata().encode())
            add(f"{dist_info}/WHEEL", _wheel_text().encode())
            add(f"{dist_info}/top_level.txt", f"{NAME}\n".encode())
            records.append(f"{dist_info}/RECORD,,")
            wheel.writestr(f"{dist_info}/RECORD", "\n".join(records) + "\n")
        return wheel_name
    finally:
        if not kept:
            shutil.rmtree(build_dir, ignore_errors=True)


def build_sdist(sdist_directory, config_settings=None):
    """Packs the source tree (without build outputs) into a .tar.gz (PEP 517)."""
    base = f"{NAME}-{_version()}"
    skipped_top = re.compile(r"^(build.*|out|results|\.git|\.cache)$")

    def wanted(info):
        parts = pathlib.PurePosixPath(info.name).parts[1:]
        if parts and skipped_top.match(parts[0]):
            return None
        if "__pycache__" in parts or info.name.endswith(".pyc"):
            return None
        return info

    name = f"{base}.tar.gz"
    with tarfile.open(pathlib.Path(sdist_directory) / name, "w:gz") as sdist:
        for entry in sorted(ROOT.iterdir()):
            sdist.add(entry, arcname=f"{base}/{entry.name}", filter=wanted)
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = _metadata().encode()
        info.size = len(data)
        sdist.addfile(info, io.BytesIO(data))
    return name
