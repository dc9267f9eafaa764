"""Packaging beyond what pyproject.toml can say: the bundled data folders become package data.

``urdf/`` and ``worlds/`` stay at the top level of the repository, where users and the docs find
them, and are installed inside the package as ``lfbullet/urdf`` and ``lfbullet/worlds`` (every
subfolder, every file), so an installed wheel runs the bundled worlds. Everything else is in
pyproject.toml.
"""

from pathlib import Path

from setuptools import find_packages, setup

DATA_FOLDERS = ("urdf", "worlds")
HERE = Path(__file__).resolve().parent


def data_packages() -> dict[str, str]:
    """Package name -> folder, for each data folder and each of its subfolders."""
    folders = [
        d
        for top in DATA_FOLDERS
        for d in [HERE / top, *sorted((HERE / top).rglob("*"))]
        if d.is_dir() and d.name != "__pycache__"
    ]
    return {
        "lfbullet." + ".".join(d.relative_to(HERE).parts): d.relative_to(HERE).as_posix()
        for d in folders
    }


if __name__ == "__main__":  # how pip's build backend runs it (tests import data_packages)
    DATA = data_packages()
    setup(
        packages=find_packages(include=["lfbullet", "lfbullet.*"]) + list(DATA),
        package_dir=DATA,
        package_data={"lfbullet": ["py.typed"], **{name: ["*"] for name in DATA}},
    )
