# kfgi target description of the nanoflann target (targets/nanoflann/README.md): k-nearest-
# neighbour search with a public KD-tree library, nobody here wrote its code. kfgi mutates the
# library's header (a copy, upstream/nanoflann.hpp) and the file that instantiates it; the runner
# is prebuilt and writes nothing for kfgi: the engine measures the cost and check.sh scores the
# answers against the unmodified program's.
target: nanoflann
root: ../..
index:
  # The translation unit to compile and the header it includes, both mutated.
  files: [targets/nanoflann/knn_search.cpp, targets/nanoflann/upstream/nanoflann.hpp]
  # Functions the runs reach, by pipeline: building the tree, searching it, and the dataset
  # interface both use. The rest of the library (the dynamic index, other metrics, radius
  # search, saving and loading) gets no pipeline: a search weighs it 0 (search.yaml).
  functions:
    "KDTreeBaseClass::divideTree":            {kernel: divideTree, pipeline: build}
    "KDTreeBaseClass::middleSplit_":          {kernel: middleSplit, pipeline: build}
    "KDTreeBaseClass::planeSplit":            {kernel: planeSplit, pipeline: build}
    "KDTreeBaseClass::computeMinMax":         {kernel: computeMinMax, pipeline: build}
    "KDTreeBaseClass::dataset_get":           {kernel: dataset, pipeline: build}
    "KDTreeBaseClass::freeIndex":             {kernel: tree-memory, pipeline: build}
    "PooledAllocator::internal_init":         {kernel: tree-memory, pipeline: build}
    "PooledAllocator::free_all":              {kernel: tree-memory, pipeline: build}
    "PooledAllocator::malloc":                {kernel: tree-memory, pipeline: build}
    "PooledAllocator::allocate":              {kernel: tree-memory, pipeline: build}
    "KDTreeSingleIndexAdaptor::init":               {kernel: buildIndex, pipeline: build}
    "KDTreeSingleIndexAdaptor::buildIndex":         {kernel: buildIndex, pipeline: build}
    "KDTreeSingleIndexAdaptor::init_vind":          {kernel: buildIndex, pipeline: build}
    "KDTreeSingleIndexAdaptor::computeBoundingBox": {kernel: buildIndex, pipeline: build}
    "KDTreeSingleIndexAdaptor::knnSearch":          {kernel: knnSearch, pipeline: search}
    "KDTreeSingleIndexAdaptor::findNeighbors":      {kernel: knnSearch, pipeline: search}
    "KDTreeSingleIndexAdaptor::searchLevel":        {kernel: searchLevel, pipeline: search}
    "KDTreeBaseClass::computeInitialDistances":     {kernel: searchLevel, pipeline: search}
    "KNNResultSet::init":      {kernel: resultSet, pipeline: search}
    "KNNResultSet::addPoint":  {kernel: resultSet, pipeline: search}
    "KNNResultSet::worstDist": {kernel: resultSet, pipeline: search}
    "KNNResultSet::full":      {kernel: resultSet, pipeline: search}
    "KNNResultSet::size":      {kernel: resultSet, pipeline: search}
    "L2_Simple_Adaptor::evalMetric": {kernel: metric, pipeline: search}
    "L2_Simple_Adaptor::accum_dist": {kernel: metric, pipeline: search}
    "knn::nearest":                   {kernel: nearest, pipeline: search}
    "Cloud::kdtree_get_point_count":  {kernel: dataset, pipeline: build}
    "Cloud::kdtree_get_pt":           {kernel: dataset, pipeline: search}
    "Cloud::kdtree_get_bbox":         {kernel: dataset, pipeline: build}
# Compile the mutated unit as the project's Release build does; link with the prebuilt runner.
build:
  compile: [g++, -std=c++20, -O3, -DNDEBUG, "-I{root}/targets/nanoflann/upstream", "-I{root}/targets/nanoflann",
            -c, "{source}", -o, "{object}"]
  link: [g++, "{objects}", "{build}/lib/libkfgi_knn_main.a", -o, "{binary}"]
  prebuilt: ["{build}/lib/libkfgi_knn_main.a"]
run: ["{binary}", "{input}"]
# The answers' quality: 1 for the exact neighbours, more for worse ones; a malformed answer
# (or a runner that finds an index out of range or twice, exit 3) is wrong.
check: ["{root}/targets/nanoflann/check.sh", "{output}", "{expected}"]
# The objectives: the work the runs count, and the checker's distance ratio (1: exact).
objectives:
  - {name: cost, metric: pipelines, better: lower}
  - {name: distance, metric: check, better: lower}
cases:
  - {name: small, role: train, input: "{root}/targets/nanoflann/cases/small.txt"}
  - {name: held-out, role: test, input: "{root}/targets/nanoflann/cases/held-out.txt"}
metrics: none
limits: {first_timeout_s: 30, timeout_factor: 5, timeout_margin_s: 5, address_space_mb: 1024, processes: 32}
# The cost: what the compiler's counters say each pipeline executed (deterministic; the runs
# take tens of milliseconds, too short for CPU time to tell variants apart).
evaluation: {reference_repeats: 1, cost: counts}
