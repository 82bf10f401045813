"""Built-in meta-model plugin of modelassess (model class ``metamodel``).

Scikit-learn estimators for the approximation models of thesis §2.4.2 —
polynomial response surface, moving least squares and the hybrid of both —
with the quality measures R² and R²_cross (§2.4.2.4) and the min–max input
standardisation (eq. 2.26).  Registered through the ``modelassess``
entry-point group like any third-party plugin.
"""
