# The engine: one library per concern. Nothing here knows KinectFusion.
find_package(SQLite3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

# core: the shared vocabulary, a leaf: errors, the statement model (files, functions, statements,
# declarations, sites, slots), outcomes, objectives, whole-file writes.
add_library(kfgi_core STATIC core/src/index_model.cpp core/src/outcome.cpp core/src/text_file.cpp
            core/src/shell.cpp)
target_include_directories(kfgi_core PUBLIC core/include)

# stats: bootstrap intervals, Wilcoxon, Mann-Whitney, hypervolume; a leaf over core.
add_library(kfgi_stats STATIC stats/src/stats.cpp)
target_include_directories(kfgi_stats PUBLIC stats/include)
target_link_libraries(kfgi_stats PUBLIC kfgi_core)

# db: the only library that includes SQLite. Migrations are embedded at build time.
file(GLOB KFGI_MIGRATIONS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/mutation-db/migrations/*.sql)
set(KFGI_MIGRATIONS_H ${CMAKE_CURRENT_BINARY_DIR}/generated/migrations.h)
add_custom_command(OUTPUT ${KFGI_MIGRATIONS_H}
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/mutation-db/migrations -DOUT=${KFGI_MIGRATIONS_H}
          -P ${CMAKE_SOURCE_DIR}/cmake/EmbedMigrations.cmake
  DEPENDS ${KFGI_MIGRATIONS} ${CMAKE_SOURCE_DIR}/cmake/EmbedMigrations.cmake)
add_library(kfgi_db STATIC db/src/db.cpp ${KFGI_MIGRATIONS_H})
target_include_directories(kfgi_db PUBLIC db/include PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(kfgi_db PUBLIC kfgi_core PRIVATE SQLite::SQLite3)

# config: target and search configs (YAML), validated.
add_library(kfgi_config STATIC config/src/config.cpp config/src/starter.cpp)
target_include_directories(kfgi_config PUBLIC config/include)
target_link_libraries(kfgi_config PUBLIC kfgi_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

# index: the only library that includes Clang headers.
add_library(kfgi_index STATIC index/src/indexer.cpp index/src/file_indexer.cpp index/src/ast_names.cpp)
target_include_directories(kfgi_index PUBLIC index/include)
target_link_libraries(kfgi_index PUBLIC kfgi_db kfgi_config PRIVATE kfgi_clang)
target_compile_definitions(kfgi_index PRIVATE KFGI_CLANG_RESOURCE_DIR="${KFGI_CLANG_RESOURCE_DIR}")

# patch: edits (statements, literals, operators), AST-exact application by byte-range splicing,
# unified diffs, mutation.
add_library(kfgi_patch STATIC patch/src/edit_rules.cpp patch/src/patch.cpp patch/src/diff.cpp patch/src/mutate.cpp patch/src/sites.cpp)
target_include_directories(kfgi_patch PUBLIC patch/include)
target_link_libraries(kfgi_patch PUBLIC kfgi_db)

# eval: build and run variants in a sandbox, classify, cache by content hash, executors.
add_library(kfgi_eval STATIC eval/src/sandbox.cpp eval/src/eval.cpp eval/src/metrics_json.cpp
            eval/src/fingerprint.cpp eval/src/reference.cpp eval/src/executor.cpp eval/src/cost.cpp eval/src/memory.cpp eval/src/counted.cpp eval/src/workspace.cpp eval/src/run_case.cpp
            eval/src/validation.cpp)
target_include_directories(kfgi_eval PUBLIC eval/include)
target_link_libraries(kfgi_eval PUBLIC kfgi_patch kfgi_config kfgi_db PRIVATE kfgi_stats nlohmann_json::nlohmann_json Threads::Threads)

# search: GISMOE + Novelty Search, NSGA-II, random; descriptors, archive, fronts; resumable runs.
add_library(kfgi_search STATIC search/src/novelty.cpp search/src/pareto.cpp search/src/method.cpp search/src/method_novelty.cpp search/src/method_nsga2.cpp search/src/method_random.cpp search/src/method_local.cpp search/src/method_sweep.cpp search/src/method_map_elites.cpp search/src/run.cpp search/src/run_folder.cpp search/src/search_config.cpp)
target_include_directories(kfgi_search PUBLIC search/include)
target_link_libraries(kfgi_search PUBLIC kfgi_eval kfgi_patch kfgi_db PRIVATE nlohmann_json::nlohmann_json yaml-cpp)

# confirm: which variants survive confirmation: interleaved A/B timing of a patch or a run's front
# (the race), minimisation (delta debugging), ablation edit by edit.
add_library(kfgi_confirm STATIC confirm/src/confirm.cpp confirm/src/confirm_run.cpp)
target_include_directories(kfgi_confirm PUBLIC confirm/include)
target_link_libraries(kfgi_confirm PUBLIC kfgi_stats kfgi_search kfgi_eval kfgi_patch kfgi_db PRIVATE nlohmann_json::nlohmann_json)

# report: what a reviewer reads: held-out re-evaluation of a run's front, reports with gnuplot
# figures, the comparison of runs.
add_library(kfgi_report STATIC report/src/report.cpp report/src/compare.cpp)
target_include_directories(kfgi_report PUBLIC report/include)
target_link_libraries(kfgi_report PUBLIC kfgi_confirm kfgi_stats kfgi_search kfgi_eval kfgi_patch kfgi_db PRIVATE nlohmann_json::nlohmann_json)
