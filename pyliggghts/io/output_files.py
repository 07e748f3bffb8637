"""Where a deck changes the file system: every output file and folder a deck makes (dumps, fix
ave/time, print, restart files, shell mkdir/mv/rm) is made through ``sim.files``.

A run's ``OutputFiles`` makes them.  The dry run (``pyliggghts check``) hands the simulation a
``DryOutputFiles`` instead: it makes nothing, but fails where making the file would fail (a
folder that does not exist and that the deck did not ask for), so a deck's ``Cannot open ...``
errors are found without a file written.
"""

import gzip
import os
import subprocess


class OutputFiles:
    dry = False

    def open(self, path, mode, **kwargs):
        return open(path, mode, **kwargs)

    def open_gzip(self, path):
        return gzip.open(path, "wb", compresslevel=6)

    def make_folders(self, folder):
        os.makedirs(folder, exist_ok=True)

    def mkdir(self, folder, mode=0o777):
        os.mkdir(folder, mode)

    def rename(self, source, target):
        os.rename(source, target)

    def replace(self, source, target):
        os.replace(source, target)

    def remove(self, path):
        os.unlink(path)

    def rmdir(self, folder):
        os.rmdir(folder)

    def shell(self, text):
        subprocess.run(text, shell=True, check=False)


class DryOutputFiles(OutputFiles):
    """Makes nothing; remembers the folders the deck would have made, so that files in them open."""

    dry = True

    def __init__(self):
        self.folders = set()  # absolute paths of the folders a run would have made
        self.skipped = []  # shell commands not run

    def _folder_ok(self, folder):
        folder = os.path.abspath(folder or ".")
        return folder in self.folders or (os.path.isdir(folder) and os.access(folder, os.W_OK))

    def open(self, path, mode, **kwargs):
        # a path is a str here, as for open(); a NUL in it fails as it would there
        if "\0" in path:
            raise ValueError("embedded null byte")
        if os.path.isdir(path) or not self._folder_ok(os.path.dirname(path)):
            raise FileNotFoundError(path)
        if os.path.exists(path) and not os.access(path, os.W_OK):
            raise PermissionError(path)
        return open(os.devnull, mode.replace("x", "w"), **kwargs)

    def open_gzip(self, path):
        self.open(path, "wb").close()
        return gzip.open(os.devnull, "wb")

    def make_folders(self, folder):
        made = os.path.abspath(folder)
        while not os.path.exists(made) and made not in self.folders:
            self.folders.add(made)  # os.makedirs would make each folder of the chain
            made = os.path.dirname(made)
        if made not in self.folders and not os.path.isdir(made):
            raise NotADirectoryError(folder)

    def mkdir(self, folder, mode=0o777):
        self.folders.add(os.path.abspath(folder))

    def rename(self, source, target):
        pass

    def replace(self, source, target):
        pass

    def remove(self, path):
        pass

    def rmdir(self, folder):
        pass

    def shell(self, text):
        self.skipped.append(text)
