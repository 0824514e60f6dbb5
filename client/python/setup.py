"""Installs the staged graspga package (build/python, made by the CMake build) offline:

    /usr/bin/python3 -m venv --system-site-packages .venv
    .venv/bin/pip install --no-build-isolation --no-index build/python
"""

from setuptools import find_packages, setup
from setuptools.dist import Distribution


class BinaryDistribution(Distribution):
    """The package carries a compiled extension (graspga/_native*.so)."""

    def has_ext_modules(self) -> bool:
        return True


setup(
    name="graspga",
    version="0.1.0",
    description="4-finger force-closure grasp planning: Python front of the graspga DDS service",
    packages=find_packages(include=["graspga", "graspga.*"]),
    package_data={"graspga": ["_native*.so"]},
    include_package_data=True,
    distclass=BinaryDistribution,
    python_requires=">=3.11",  # Debian bookworm's, as pyproject.toml targets
    install_requires=[],  # numpy, tqdm and yaml come from Debian (python3-numpy, python3-tqdm, python3-yaml)
    entry_points={"console_scripts": ["graspga = graspga.cli:main"]},
)
