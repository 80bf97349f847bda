"""The built-in robot and episode suite, shipped as package data.

Read them with :func:`importlib.resources.files`; ``robocheck examples DIR``
copies them out as a starting point for one's own.
"""
