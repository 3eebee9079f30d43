<ServerManagerConfiguration>
  <!-- The plugin MatrixTree (ParaView/CMakeLists.txt). Sources > MatrixTree: the channel;
       Filters > MatrixTree: the probe filter, whose Locator property holds the locator proxy. -->
  <ProxyGroup name="sources">
    <SourceProxy name="MatrixTreeChannel" class="vtkMatrixTreeTetSceneSource"
      label="Matrix Tree Channel">
      <Documentation short_help="A CFD-like channel around a cylinder, with an analytic flow.">
        vtkMatrixTreeTetSceneSource's scenes: the channel [0,20]x[0,8]x[0,4] around a cylinder
        of radius 0.5 (TetGen's tetrahedra and a graded boundary layer, optionally of prisms and
        pyramids), the unit cube, or slivers; the channel carries the point arrays velocity and
        pressure of a potential flow with a no-slip layer.
      </Documentation>
      <IntVectorProperty name="Scene" command="SetScene" number_of_elements="1"
        default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="UnitCube"/>
          <Entry value="1" text="Channel"/>
          <Entry value="2" text="Slivers"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <IdTypeVectorProperty name="TargetNumberOfCells" command="SetTargetNumberOfCells"
        number_of_elements="1" default_values="20000">
        <IntRangeDomain name="range" min="6" max="4000000"/>
      </IdTypeVectorProperty>
      <IntVectorProperty name="HybridBoundaryLayer" command="SetHybridBoundaryLayer"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>The channel's boundary layer as prisms, pyramids and tetrahedra.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FarFromOrigin" command="SetFarFromOrigin" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Scaled to cells of 1e-3 and moved to (1e6, 1e6, 1e6).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="MatrixTree"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <!-- The locator: a proxy of its own so that the probe filter's "Locator" property
       (SetLocatorPrototype) can hold it; TreeType, Precision, Backend, LeafBudget. -->
  <ProxyGroup name="matrixtree_locators">
    <Proxy name="MatrixTreeLocator" class="vtkMatrixTreeLocator" label="Matrix Tree Locator">
      <Documentation short_help="Matrix-tree cell locator (octree / kd-tree, OpenCL or host).">
        vtkMatrixTreeLocator: pointerless octree or kd-tree stored as one block-sparse matrix
        per level, for triangle surfaces and meshes of linear volume cells.
      </Documentation>
      <IntVectorProperty name="TreeType" command="SetTreeType" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Octree"/>
          <Entry value="1" text="KdTree"/>
          <Entry value="2" text="GeneralKdTree"/>
        </EnumerationDomain>
        <Documentation>Octree, kd-tree (midpoint splits) or general kd-tree (stored splits).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Precision" command="SetPrecision" number_of_elements="1"
        default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Float32"/>
          <Entry value="1" text="Float64"/>
          <Entry value="2" text="Adaptive"/>
        </EnumerationDomain>
        <Documentation>Arithmetic of batch queries; Adaptive is certified.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Backend" command="SetBackend" number_of_elements="1"
        default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto"/>
          <Entry value="1" text="OpenCL"/>
          <Entry value="2" text="Host"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="LeafBudget" command="SetLeafBudget" number_of_elements="1"
        default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Split a node holding more cells than this (0: chosen from the input).</Documentation>
      </IntVectorProperty>
    </Proxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="MatrixTreeProbe" class="vtkMatrixTreeProbeFilter"
      label="Matrix Tree Probe">
      <Documentation short_help="Probe a volume mesh at the input's points (matrix tree).">
        Samples the point and cell arrays of the Source (an unstructured grid of linear volume
        cells, or a composite of them) at the points of the Input, locating all points in one
        batch query of a vtkMatrixTreeLocator, exactly (ties: the smallest cell id). As ParaView's Resample With Dataset, the output has the
        Input's structure and a vtkValidPointMask array.
      </Documentation>
      <!-- Port 0: the points (like ResampleWithDataset's "DestinationMesh"). -->
      <InputProperty name="Input" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <Documentation>The dataset whose points are probed.</Documentation>
      </InputProperty>
      <!-- Port 1: the mesh sampled (ResampleWithDataset's "SourceDataArrays"). -->
      <InputProperty name="Source" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <Documentation>The mesh whose arrays are sampled.</Documentation>
      </InputProperty>

      <ProxyProperty name="Locator" command="SetLocatorPrototype" label="Locator">
        <ProxyListDomain name="proxy_list">
          <Proxy group="matrixtree_locators" name="MatrixTreeLocator"/>
        </ProxyListDomain>
        <Documentation>The settings of the locators built for the source.</Documentation>
      </ProxyProperty>

      <IntVectorProperty name="PassPointArrays" command="SetPassPointArrays"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="PassCellArrays" command="SetPassCellArrays"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="PassFieldArrays" command="SetPassFieldArrays"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="OutputCellIds" command="SetOutputCellIds"
        number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="OutputParametricCoordinates"
        command="SetOutputParametricCoordinates" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <StringVectorProperty name="ValidPointMaskArrayName" command="SetValidPointMaskArrayName"
        number_of_elements="1" default_values="vtkValidPointMask" panel_visibility="advanced"/>

      <!-- Read-only figures of the last update (UpdatePipeline, then UpdatePropertyInformation). -->
      <IntVectorProperty name="NumberOfLocatorBuilds" command="GetNumberOfLocatorBuilds"
        information_only="1" number_of_elements="1" default_values="0"/>
      <DoubleVectorProperty name="LastBuildSeconds" command="GetLastBuildSeconds"
        information_only="1" number_of_elements="1" default_values="0"/>
      <DoubleVectorProperty name="LastLocateSeconds" command="GetLastLocateSeconds"
        information_only="1" number_of_elements="1" default_values="0"/>
      <StringVectorProperty name="LastBackendUsed" command="GetLastBackendUsed"
        information_only="1"/>

      <Hints>
        <ShowInMenu category="MatrixTree"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="MatrixTreeRayCastImage" class="vtkMatrixTreeRayCastImageFilter"
      label="Matrix Tree Ray Cast Image">
      <Documentation short_help="Ray cast a surface or a volume into an image (matrix tree).">
        vtkMatrixTreeRayCastImageFilter: our ray-cast mappers as a filter. SURFACE traces the
        input's surface (watertight, exact first hits) under a headlight, colored by an array;
        VOLUME integrates a point array through the input's cells exactly. The output is an
        image with the point arrays RGBA (show it with Map Scalars off) and Depth.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" optional="1"/>
      </InputProperty>
      <IntVectorProperty name="Mode" command="SetMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Surface"/>
          <Entry value="1" text="Volume"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <StringVectorProperty name="ColorArrayName" command="SetColorArrayName"
        number_of_elements="1" default_values="">
        <ArrayListDomain name="array_list" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point (or, for Surface, cell) array that colors the picture.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="AutomaticScalarRange" command="SetAutomaticScalarRange"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <DoubleVectorProperty name="ScalarRange" command="SetScalarRange" number_of_elements="2"
        default_values="0 1"/>
      <IntVectorProperty name="ImageSize" command="SetImageSize" number_of_elements="2"
        default_values="800 600">
        <IntRangeDomain name="range" min="1 1" max="16384 16384"/>
      </IntVectorProperty>
      <IntVectorProperty name="AutomaticCamera" command="SetAutomaticCamera"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Look from the direction of CameraPosition seen from CameraFocalPoint, at
          the whole input.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CameraPosition" command="SetCameraPosition"
        number_of_elements="3" default_values="1 -1 1"/>
      <DoubleVectorProperty name="CameraFocalPoint" command="SetCameraFocalPoint"
        number_of_elements="3" default_values="0 0 0"/>
      <DoubleVectorProperty name="CameraViewUp" command="SetCameraViewUp"
        number_of_elements="3" default_values="0 0 1"/>
      <DoubleVectorProperty name="ViewAngle" command="SetViewAngle" number_of_elements="1"
        default_values="30">
        <DoubleRangeDomain name="range" min="1" max="179"/>
      </DoubleVectorProperty>
      <ProxyProperty name="Locator" command="SetLocatorPrototype" label="Locator">
        <ProxyListDomain name="proxy_list">
          <Proxy group="matrixtree_locators" name="MatrixTreeLocator"/>
        </ProxyListDomain>
      </ProxyProperty>
      <DoubleVectorProperty name="LastTraceSeconds" command="GetLastTraceSeconds"
        information_only="1" number_of_elements="1" default_values="0"/>
      <Hints>
        <ShowInMenu category="MatrixTree"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
