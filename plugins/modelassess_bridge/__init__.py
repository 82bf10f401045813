"""Built-in bridge–vehicle interaction plugin of modelassess.

Model classes ``loading``, ``vehicle``, ``bridge``, ``bearing`` and ``road``
with their partial models (thesis ch. 3–4).  Registered through the
``modelassess`` entry-point group like any third-party plugin.
"""
