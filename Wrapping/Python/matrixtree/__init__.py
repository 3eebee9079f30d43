"""MatrixTree for VTK: pointerless octrees and kd-trees (one block-sparse matrix per level)
built in OpenCL, as VTK locators, filters and mappers.

    from matrixtree import vtkTetGenMesher, vtkMatrixTreeOpenCLContext

Every class is a VTK object and composes with ``vtkmodules`` pipelines as usual.
"""
# VTK's own modules first: our wrapped classes derive from theirs.
import vtkmodules.vtkCommonCore  # noqa: F401
import vtkmodules.vtkCommonDataModel  # noqa: F401
import vtkmodules.vtkCommonExecutionModel  # noqa: F401
import vtkmodules.vtkParallelCore  # noqa: F401
import vtkmodules.vtkRenderingCore  # noqa: F401
import vtkmodules.vtkRenderingVolume  # noqa: F401

from .vtkMatrixTreeCore import *  # noqa: F401,F403
from .vtkMatrixTreeFilters import *  # noqa: F401,F403
from .vtkMatrixTreeFiltersParallel import *  # noqa: F401,F403
from .vtkMatrixTreeRendering import *  # noqa: F401,F403

__version__ = "@PROJECT_VERSION@"
