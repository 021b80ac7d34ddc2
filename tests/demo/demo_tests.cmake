# Demo tests (included by tests/CMakeLists.txt): headless lrc-demo on lavapipe with
# the Khronos validation layer (any warning/error makes lrc-demo exit non-zero),
# then lrc_check_frames checks the PNGs: no blank frame, the bent frame differs
# from the rest frame around a handle (the morph scene: the last frame differs from
# the first).
if(TARGET lrc-demo AND TARGET lrc-bake)
  find_package(PNG REQUIRED)
  add_executable(lrc_check_frames ${CMAKE_CURRENT_LIST_DIR}/check_frames.cpp)
  target_compile_features(lrc_check_frames PRIVATE cxx_std_17)
  target_link_libraries(lrc_check_frames PRIVATE PNG::PNG lrc_warnings)

  set(lrc_lavapipe_icd /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
  if(NOT EXISTS ${lrc_lavapipe_icd})
    file(GLOB lrc_lavapipe_candidates /usr/share/vulkan/icd.d/lvp_icd*.json /usr/local/share/vulkan/icd.d/lvp_icd*.json)
    list(LENGTH lrc_lavapipe_candidates lrc_n)
    if(lrc_n GREATER 0)
      list(GET lrc_lavapipe_candidates 0 lrc_lavapipe_icd)
    endif()
  endif()
  set(lrc_demo_env "VK_ICD_FILENAMES=${lrc_lavapipe_icd}" "VK_DRIVER_FILES=${lrc_lavapipe_icd}")

  set(lrc_demo_frames 8)
  # demo_headless_ID (8 frames 0.25 s apart at 320x240 into demo_frames/ID, validation
  # clean) with the scene ARGS, and demo_check_ID (lrc_check_frames) on its frames.
  function(lrc_demo_run id)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/${id})
    add_test(NAME demo_headless_${id}
      COMMAND lrc-demo --headless --validate --frames ${lrc_demo_frames} --size 320x240 --dt 0.25 ${ARGN} --out ${out})
    set_tests_properties(demo_headless_${id} PROPERTIES ENVIRONMENT "${lrc_demo_env}"
      FIXTURES_SETUP demo_frames_${id} TIMEOUT 300
      FAIL_REGULAR_EXPRESSION "validation (WARNING|ERROR)")
    add_test(NAME demo_check_${id} COMMAND lrc_check_frames ${out} --frames ${lrc_demo_frames})
    set_tests_properties(demo_check_${id} PROPERTIES FIXTURES_REQUIRED demo_frames_${id})
  endfunction()
  foreach(scene creature cactus figure)
    lrc_demo_run(${scene} --scene ${scene})
  endforeach()

  # The skinned arm (lrc-make-samples bakes it with its skeleton and its clips "twist"
  # and "wave"): the "twist" clip (the wrist to 135 then 270 degrees about the
  # forearm) played as an engine plays it, through the runtime's sampler, forward
  # kinematics, handle transforms from joints and the PoseJob, lrc beside linear
  # blend skinning (both), and each alone in the same place (lrc, lbs). Frames
  # 0.25 s apart: the last (1.75 s, 236 degrees) differs from frame 0 around a
  # handle (the stripes turn); the lrc and LBS runs draw the same rest frame, and
  # their last frames differ between the elbow and wrist cores (the wrist's blend
  # zone, where LBS candy-wraps) but not around the shoulder (at rest in both).
  foreach(view both lrc lbs dqs)
    lrc_demo_run(arm_${view} --scene arm --clip twist --skinning ${view})
  endforeach()
  # Dual quaternion skinning alone (dqs) keeps the wrist's blend zone where LBS
  # candy-wraps it, and agrees with LBS around the shoulder (at rest in both).
  add_test(NAME demo_check_arm_dqs_differs_from_lbs_at_the_twist
    COMMAND lrc_check_frames ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/arm_dqs --frames ${lrc_demo_frames}
            --against ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/arm_lbs --at arm/elbow+arm/wrist --calm arm/shoulder)
  set_tests_properties(demo_check_arm_dqs_differs_from_lbs_at_the_twist PROPERTIES
    FIXTURES_REQUIRED "demo_frames_arm_dqs;demo_frames_arm_lbs")
  # All three side by side (lrc, DQS above it, LBS above that: the arm is long),
  # each labelled: every label is drawn and every copy moves around a handle.
  lrc_demo_run(arm_all --scene arm --clip twist --skinning all)
  add_test(NAME demo_check_arm_all_copies
    COMMAND lrc_check_frames ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/arm_all --frames ${lrc_demo_frames} --copies)
  set_tests_properties(demo_check_arm_all_copies PROPERTIES FIXTURES_REQUIRED demo_frames_arm_all)
  set_tests_properties(demo_headless_arm_all PROPERTIES
    PASS_REGULAR_EXPRESSION "lrc [0-9.]+ ms \\(refine [0-9]+/[0-9]+ it\\) \\| DQS [0-9.]+ ms \\| LBS [0-9.]+ ms")
  # --clip none: the procedural joint motion that an asset without clips plays.
  lrc_demo_run(arm_procedural --scene arm --clip none)
  add_test(NAME demo_check_arm_lbs_differs_at_the_twist
    COMMAND lrc_check_frames ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/arm_lrc --frames ${lrc_demo_frames}
            --against ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/arm_lbs --at arm/elbow+arm/wrist --calm arm/shoulder)
  set_tests_properties(demo_check_arm_lbs_differs_at_the_twist PROPERTIES
    FIXTURES_REQUIRED "demo_frames_arm_lrc;demo_frames_arm_lbs")
  # A clip the asset lacks is refused, naming the clips it has.
  add_test(NAME demo_rejects_unknown_clip
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:lrc-demo>;--headless;--frames;2;--size;64x64;--scene;arm;--clip;nope;--out;${CMAKE_CURRENT_BINARY_DIR}/demo_frames/clip_bad"
            "-DEXPECT=--clip nope: the asset has no such clip \\(it has: twist, wave\\)"
            -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
  set_tests_properties(demo_rejects_unknown_clip PROPERTIES ENVIRONMENT "${lrc_demo_env}")

  # A --source that is not the asset's glTF is refused, saying why.
  add_test(NAME demo_rejects_missing_source
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:lrc-demo>;--headless;--frames;1;--size;64x64;--scene;arm;--source;${CMAKE_CURRENT_BINARY_DIR}/no_such_character.glb;--out;${CMAKE_CURRENT_BINARY_DIR}/demo_frames/source_bad"
            "-DEXPECT=--source [^ ]*no_such_character.glb: cannot open \\(not found, or not a regular file\\)" -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
  set_tests_properties(demo_rejects_missing_source PROPERTIES ENVIRONMENT "${lrc_demo_env}")

  # fox.glb from the shared meshes (skipped when absent), baked with its skin: the
  # Walk clip played lrc beside LBS, textured with the glTF's baseColorTexture
  # (--source); drawn alone textured and untextured, the two differ (the texture
  # is drawn); a --source of another character is refused.
  set(lrc_fox_glb ${LRC_SHARED_MESHES}/fox.glb)
  if(EXISTS ${lrc_fox_glb})
    set(lrc_fox ${CMAKE_CURRENT_BINARY_DIR}/demo_fox.lrc)
    add_test(NAME demo_bake_fox COMMAND lrc-bake ${lrc_fox_glb} --rig skin -o ${lrc_fox})
    set_tests_properties(demo_bake_fox PROPERTIES FIXTURES_SETUP demo_fox_asset)
    lrc_demo_run(fox_walk --scene ${lrc_fox} --clip Walk --source ${lrc_fox_glb})
    lrc_demo_run(fox_textured --scene ${lrc_fox} --clip Walk --skinning lrc --source ${lrc_fox_glb})
    lrc_demo_run(fox_plain --scene ${lrc_fox} --clip Walk --skinning lrc)
    foreach(id fox_walk fox_textured fox_plain)
      set_tests_properties(demo_headless_${id} PROPERTIES FIXTURES_REQUIRED demo_fox_asset)
    endforeach()
    add_test(NAME demo_check_fox_texture_drawn
      COMMAND lrc_check_frames ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/fox_textured --frames ${lrc_demo_frames}
              --differs ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/fox_plain)
    set_tests_properties(demo_check_fox_texture_drawn PROPERTIES
      FIXTURES_REQUIRED "demo_frames_fox_textured;demo_frames_fox_plain")
    if(EXISTS ${LRC_SHARED_MESHES}/cesium-man.glb)
      add_test(NAME demo_rejects_source_of_another_character
        COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:lrc-demo>;--headless;--frames;1;--size;64x64;--scene;${lrc_fox};--source;${LRC_SHARED_MESHES}/cesium-man.glb;--out;${CMAKE_CURRENT_BINARY_DIR}/demo_frames/source_other"
                "-DEXPECT=cesium-man.glb: its mesh 0 has [0-9]+ vertices, the asset 1728 render vertices: not the file it was baked from"
                -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
      set_tests_properties(demo_rejects_source_of_another_character PROPERTIES ENVIRONMENT "${lrc_demo_env}"
        FIXTURES_REQUIRED demo_fox_asset)
    endif()
  else()
    message(STATUS "demo tests: ${lrc_fox_glb} absent, the fox tests are skipped")
  endif()

  # A character over three meshes on one skin (lrc_material_tests writes it): lrc-bake
  # bakes all three, and --source accepts it and textures the two meshes whose
  # material samples the texture (the third is reported and drawn in the factor).
  if(TARGET lrc_demo_material AND TARGET lrc_offline)
    set(lrc_three_glb ${CMAKE_CURRENT_BINARY_DIR}/demo_three_meshes.glb)
    set(lrc_three ${CMAKE_CURRENT_BINARY_DIR}/demo_three_meshes.lrc)
    add_test(NAME demo_bake_three_meshes COMMAND lrc-bake ${lrc_three_glb} --rig skin -o ${lrc_three})
    set_tests_properties(demo_bake_three_meshes PROPERTIES
      FIXTURES_REQUIRED demo_three_meshes_glb FIXTURES_SETUP demo_three_meshes_asset)
    lrc_demo_run(three_meshes_source --scene ${lrc_three} --clip none --skinning lrc --dt 0.05 --source ${lrc_three_glb})
    lrc_demo_run(three_meshes_plain --scene ${lrc_three} --clip none --skinning lrc --dt 0.05)
    set_tests_properties(demo_headless_three_meshes_source demo_headless_three_meshes_plain PROPERTIES
      FIXTURES_REQUIRED demo_three_meshes_asset)
    set_tests_properties(demo_headless_three_meshes_source PROPERTIES
      PASS_REGULAR_EXPRESSION "mesh 2 'eyes' primitive 0: material 'eyes' is drawn untextured.*wrote 8 frames")
    add_test(NAME demo_check_three_meshes_texture_drawn
      COMMAND lrc_check_frames ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/three_meshes_source --frames ${lrc_demo_frames}
              --differs ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/three_meshes_plain)
    set_tests_properties(demo_check_three_meshes_texture_drawn PROPERTIES
      FIXTURES_REQUIRED "demo_frames_three_meshes_source;demo_frames_three_meshes_plain")
    # The same file baked with --mesh 1 (the balls alone): --source finds that mesh from
    # the asset's rest positions and draws it in its own material.
    set(lrc_three_balls ${CMAKE_CURRENT_BINARY_DIR}/demo_three_meshes_balls.lrc)
    add_test(NAME demo_bake_three_meshes_balls
      COMMAND lrc-bake ${lrc_three_glb} --rig skin --mesh 1 -o ${lrc_three_balls})
    set_tests_properties(demo_bake_three_meshes_balls PROPERTIES
      FIXTURES_REQUIRED demo_three_meshes_glb FIXTURES_SETUP demo_three_meshes_balls_asset)
    lrc_demo_run(three_meshes_balls_source --scene ${lrc_three_balls} --clip none --skinning lrc --dt 0.05
      --source ${lrc_three_glb})
    set_tests_properties(demo_headless_three_meshes_balls_source PROPERTIES
      FIXTURES_REQUIRED demo_three_meshes_balls_asset
      PASS_REGULAR_EXPRESSION "demo_three_meshes.glb: mesh 1 'balls' alone, material 'balls', baseColorTexture image 0.*wrote 8 frames")
  endif()

  # The scripted mouse drag (--drag HANDLE --to X,Y: the same pick -> ray -> plane ->
  # translation path as the mouse) of the cactus's right arm as a position-only
  # handle, the other handles at rest (--dt 0), refined (the default) and one-shot,
  # grabbed by its pivot and by a vertex (closed loop, 24 frames to settle): the
  # grabbed point lands under the cursor, the handle stays rigid about its pivot
  # target, the frame changes around the arm only, and refined and one-shot
  # frames differ.
  foreach(mode refined oneshot vertex_refined vertex_oneshot)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/drag_${mode})
    set(args --frames 4 --to 215,130)
    if(mode MATCHES "vertex")
      set(args --frames 24 --to 240,85 --grab vertex)
    endif()
    if(mode MATCHES "oneshot")
      list(APPEND args --iterations 0)
    endif()
    list(GET args 1 frames)
    add_test(NAME demo_headless_drag_${mode}
      COMMAND lrc-demo --headless --validate --size 320x240 --dt 0 --scene cactus --drag arm_right/tip ${args}
              --out ${out})
    set_tests_properties(demo_headless_drag_${mode} PROPERTIES ENVIRONMENT "${lrc_demo_env}"
      FIXTURES_SETUP demo_frames_drag_${mode} TIMEOUT 300
      FAIL_REGULAR_EXPRESSION "validation (WARNING|ERROR)|failed")
    add_test(NAME demo_check_drag_${mode} COMMAND lrc_check_frames ${out} --frames ${frames} --drag)
    set_tests_properties(demo_check_drag_${mode} PROPERTIES FIXTURES_REQUIRED demo_frames_drag_${mode})
  endforeach()
  foreach(grab "" vertex_)
    set(frames 4)
    if(grab STREQUAL "vertex_")
      set(frames 24)
    endif()
    add_test(NAME demo_check_${grab}refined_differs_from_oneshot
      COMMAND lrc_check_frames ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/drag_${grab}refined --frames ${frames}
              --differs ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/drag_${grab}oneshot)
    set_tests_properties(demo_check_${grab}refined_differs_from_oneshot PROPERTIES
      FIXTURES_REQUIRED "demo_frames_drag_${grab}refined;demo_frames_drag_${grab}oneshot")
  endforeach()
  # A handle the scene does not have is refused, naming the ones it has.
  add_test(NAME demo_drag_rejects_unknown_handle
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:lrc-demo>;--headless;--frames;2;--size;64x64;--scene;cactus;--drag;arm/nope;--to;1,1;--out;${CMAKE_CURRENT_BINARY_DIR}/demo_frames/drag_bad"
            "-DEXPECT=--drag arm/nope: scene cactus has no such handle \\(it has: top/crown, arm_right/tip, arm_left/tip\\)"
            -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
  set_tests_properties(demo_drag_rejects_unknown_handle PROPERTIES ENVIRONMENT "${lrc_demo_env}")

  # The morph scene (lrc-morph in-betweens, played back): needs lrc-morph at build time.
  # No handles: the checker checks that the last frame differs from the first.
  if(TARGET lrc-morph)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/demo_frames/morph)
    add_test(NAME demo_headless_morph
      COMMAND lrc-demo --headless --validate --frames ${lrc_demo_frames} --size 320x240 --dt 0.25 --scene morph
              --out ${out})
    set_tests_properties(demo_headless_morph PROPERTIES ENVIRONMENT "${lrc_demo_env}"
      FIXTURES_SETUP demo_frames_morph TIMEOUT 300
      FAIL_REGULAR_EXPRESSION "validation (WARNING|ERROR)")
    add_test(NAME demo_check_morph COMMAND lrc_check_frames ${out} --frames ${lrc_demo_frames} --changed)
    set_tests_properties(demo_check_morph PROPERTIES FIXTURES_REQUIRED demo_frames_morph)

    # A malformed in-between is refused with a clear message (file:line).
    set(bad ${CMAKE_CURRENT_BINARY_DIR}/demo_bad_morph)
    file(MAKE_DIRECTORY ${bad}/morph)
    file(WRITE ${bad}/morph/rotation_000.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    file(WRITE ${bad}/morph/rotation_001.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
    add_test(NAME demo_morph_rejects_malformed_obj
      COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:lrc-demo>;--headless;--frames;1;--size;64x64;--scene;morph;--samples;${bad};--out;${CMAKE_CURRENT_BINARY_DIR}/demo_frames/bad_morph"
              "-DEXPECT=rotation_001.obj:4: face index 4 out of range" -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
  endif()

  # A Vulkan init failure must be a clear non-zero exit: point the loader at no driver.
  set(lrc_no_icd ${CMAKE_CURRENT_BINARY_DIR}/no_such_icd.json)
  add_test(NAME demo_no_vulkan_fails_cleanly
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:lrc-demo>;--headless;--frames;1;--size;64x64;--scene;creature;--out;${CMAKE_CURRENT_BINARY_DIR}/demo_frames/none"
            "-DEXPECT=Vulkan initialisation failed" -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
  set_tests_properties(demo_no_vulkan_fails_cleanly PROPERTIES
    ENVIRONMENT "VK_ICD_FILENAMES=${lrc_no_icd};VK_DRIVER_FILES=${lrc_no_icd}")

  # The messenger really counts: a deliberate invalid call must fail the run.
  add_test(NAME demo_validation_counter_fails_run
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:lrc-demo>;--headless;--validate;--inject-validation-error;--frames;1;--size;64x64;--scene;creature;--out;${CMAKE_CURRENT_BINARY_DIR}/demo_frames/inject"
            "-DEXPECT=validation reported 0 warning\\(s\\) and 1 error" -P ${CMAKE_CURRENT_LIST_DIR}/expect_failure.cmake)
  set_tests_properties(demo_validation_counter_fails_run PROPERTIES ENVIRONMENT "${lrc_demo_env}")

  # Windowed smoke test on a virtual X server: swapchain, refinement toggled, a
  # scripted mouse drag of a handle's pivot (it must land under the cursor), one
  # resize, one scene switch.
  find_program(LRC_XVFB_RUN xvfb-run)
  if(LRC_XVFB_RUN)
    add_test(NAME demo_windowed_smoke
      COMMAND ${LRC_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:lrc-demo> --validate --frames 60 --size 640x400
              --scene cactus)
    set_tests_properties(demo_windowed_smoke PROPERTIES ENVIRONMENT "${lrc_demo_env}" TIMEOUT 120
      PASS_REGULAR_EXPRESSION "windowed drag of top/crown landed.*validation clean"
      FAIL_REGULAR_EXPRESSION "validation (WARNING|ERROR)|failed")
    # The skinned arm drawn three ways in a window, then S (the next view: lrc alone).
    add_test(NAME demo_windowed_smoke_skinning_all
      COMMAND ${LRC_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:lrc-demo> --validate --frames 60 --size 640x400
              --scene arm --skinning all)
    set_tests_properties(demo_windowed_smoke_skinning_all PROPERTIES ENVIRONMENT "${lrc_demo_env}" TIMEOUT 120
      PASS_REGULAR_EXPRESSION "windowed drag of arm/shoulder landed.*skinned view lrc.*validation clean"
      FAIL_REGULAR_EXPRESSION "validation (WARNING|ERROR)|failed")
    if(TARGET lrc-morph)  # the morph playback in a window, then the switch to the next scene
      add_test(NAME demo_windowed_smoke_morph
        COMMAND ${LRC_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:lrc-demo> --validate --frames 60 --size 640x400
                --scene morph)
      set_tests_properties(demo_windowed_smoke_morph PROPERTIES ENVIRONMENT "${lrc_demo_env}" TIMEOUT 120
        PASS_REGULAR_EXPRESSION "validation clean" FAIL_REGULAR_EXPRESSION "validation (WARNING|ERROR)|failed")
    endif()
  endif()
endif()
