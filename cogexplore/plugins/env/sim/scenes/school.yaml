# School (paper Table 1: 1287 m²; tasks WE "find the whiteboard eraser", BS "find the bookshelf").
# A 47 m x 29 m school: an east-west corridor with classrooms, a library, a gym, bathrooms and an
# entrance hall. Every classroom has a whiteboard and desks (semantic cues for an eraser), but
# the only eraser lies on the teacher's desk of classroom 4; markers, books and staplers are its
# look-alikes. Bookshelves stand in the library and classroom 1; cabinets and lockers resemble them.
name: school
description: School building with classrooms along a corridor, library, gym and entrance hall.
defaults: {wall_height: 3.2, wall_thickness: 0.2, door_width: 1.2, door_height: 2.2}
rooms:
  - {id: corridor, type: hallway, rect: [0, 12, 47, 15], name: main corridor}
  - {id: classroom_1, type: classroom, rect: [0, 0, 9, 12], name: classroom 1}
  - {id: classroom_2, type: classroom, rect: [9, 0, 18, 12], name: classroom 2}
  - {id: library, type: library, rect: [18, 0, 27, 12]}
  - {id: classroom_3, type: classroom, rect: [27, 0, 36, 12], name: classroom 3}
  - {id: bathroom_s, type: bathroom, rect: [36, 0, 40, 12], name: bathrooms}
  - {id: storage, type: storage, rect: [40, 0, 47, 12]}
  - {id: classroom_4, type: classroom, rect: [0, 15, 10, 29], name: classroom 4}
  - {id: hall, type: lobby, rect: [10, 15, 20, 29], name: entrance hall}
  - {id: classroom_5, type: classroom, rect: [20, 15, 29, 29], name: classroom 5}
  - {id: gym, type: gym, rect: [29, 15, 47, 29]}
doors:
  - {at: [7.5, 12]}
  - {at: [10.5, 12]}
  - {at: [20.0, 12], width: 1.6}
  - {at: [25.0, 12], width: 1.6}
  - {at: [34.5, 12]}
  - {at: [38.0, 12]}
  - {at: [43.0, 12]}
  - {at: [8.5, 15]}
  - {at: [15.0, 15], width: 4.0, height: null}   # hall opens onto the corridor
  - {at: [21.5, 15]}
  - {at: [31.0, 15], width: 2.0}
  - {at: [43.0, 15], width: 2.0}
  - {at: [9, 6]}                                 # classroom 1 <-> classroom 2
windows:
  - {at: [4.5, 12], width: 3.0, sill: 0.9}       # classroom windows onto the corridor
  - {at: [13.5, 12], width: 3.0, sill: 0.9}
  - {at: [31.5, 12], width: 3.0, sill: 0.9}
  - {at: [4.0, 15], width: 3.0, sill: 0.9}
  - {at: [25.0, 15], width: 3.0, sill: 0.9}
  - {at: [15.0, 29], width: 6.0, sill: 0.0}      # glass front of the entrance hall
  - {at: [4.5, 0], width: 5.0, sill: 0.9}
  - {at: [13.5, 0], width: 5.0, sill: 0.9}
  - {at: [22.5, 0], width: 5.0, sill: 0.9}
  - {at: [31.5, 0], width: 5.0, sill: 0.9}
  - {at: [5.0, 29], width: 5.0, sill: 0.9}
  - {at: [24.5, 29], width: 5.0, sill: 0.9}
objects:
  # --- classroom 4: the eraser ---
  - {id: c4_teacher_desk, class: desk, at: [2.0, 26.0], yaw_deg: 90}
  - {id: eraser, class: whiteboard eraser, on: c4_teacher_desk, at: [2.2, 25.7]}
  - {id: c4_marker, class: marker, on: c4_teacher_desk, at: [1.9, 26.4]}
  - {id: c4_whiteboard, class: whiteboard, at: [0.1, 22.0], on: wall}
  - {id: c4_desk1, class: desk, at: [5.0, 18.5]}
  - {id: c4_desk2, class: desk, at: [8.0, 18.5]}
  - {id: c4_desk3, class: desk, at: [5.0, 21.5]}
  - {id: c4_desk4, class: desk, at: [8.0, 21.5]}
  - {id: c4_desk5, class: desk, at: [5.0, 24.5]}
  - {id: c4_desk6, class: desk, at: [8.0, 24.5]}
  - {id: c4_chair1, class: chair, at: [5.0, 19.3]}
  - {id: c4_chair2, class: chair, at: [8.0, 19.3]}
  - {id: c4_chair3, class: chair, at: [5.0, 22.3]}
  - {id: c4_chair4, class: chair, at: [8.0, 22.3]}
  - {id: c4_chair5, class: chair, at: [5.0, 25.3]}
  - {id: c4_chair6, class: chair, at: [8.0, 25.3]}
  - {id: c4_trash, class: trash can, at: [9.5, 28.5]}
  - {id: c4_globe_cab, class: cabinet, at: [9.5, 16.5], yaw_deg: 90}
  - {id: c4_globe, class: globe, on: c4_globe_cab}
  # --- classroom 1: bookshelves ---
  - {id: c1_whiteboard, class: whiteboard, at: [4.5, 0.1], on: wall, z: 1.0}
  - {id: c1_teacher_desk, class: desk, at: [4.5, 1.6]}
  - {id: c1_book, class: book, on: c1_teacher_desk}
  - {id: c1_shelf1, class: bookshelf, at: [0.3, 8.0], yaw_deg: 90}
  - {id: c1_shelf2, class: bookshelf, at: [0.3, 9.2], yaw_deg: 90}
  - {id: c1_desk1, class: desk, at: [3.0, 5.0]}
  - {id: c1_desk2, class: desk, at: [6.0, 5.0]}
  - {id: c1_desk3, class: desk, at: [3.0, 8.5]}
  - {id: c1_desk4, class: desk, at: [6.0, 8.5]}
  - {id: c1_chair1, class: chair, at: [3.0, 5.8]}
  - {id: c1_chair2, class: chair, at: [6.0, 5.8]}
  - {id: c1_chair3, class: chair, at: [3.0, 9.3]}
  - {id: c1_chair4, class: chair, at: [6.0, 9.3]}
  # --- classroom 2 ---
  - {id: c2_whiteboard, class: whiteboard, at: [13.5, 0.1], on: wall, z: 1.0}
  - {id: c2_teacher_desk, class: desk, at: [13.5, 1.6]}
  - {id: c2_stapler, class: stapler, on: c2_teacher_desk}
  - {id: c2_desk1, class: desk, at: [12.0, 5.0]}
  - {id: c2_desk2, class: desk, at: [15.0, 5.0]}
  - {id: c2_desk3, class: desk, at: [12.0, 8.5]}
  - {id: c2_desk4, class: desk, at: [15.0, 8.5]}
  - {id: c2_chair1, class: chair, at: [12.0, 5.8]}
  - {id: c2_chair2, class: chair, at: [15.0, 5.8]}
  - {id: c2_chair3, class: chair, at: [12.0, 9.3]}
  - {id: c2_chair4, class: chair, at: [15.0, 9.3]}
  - {id: c2_cabinet, class: cabinet, at: [17.7, 3.0], yaw_deg: 90}
  # --- library ---
  - {id: lib_shelf1, class: bookshelf, at: [20.0, 0.3]}
  - {id: lib_shelf2, class: bookshelf, at: [21.0, 0.3]}
  - {id: lib_shelf3, class: bookshelf, at: [24.0, 0.3]}
  - {id: lib_shelf4, class: bookshelf, at: [25.0, 0.3]}
  - {id: lib_shelf5, class: bookshelf, at: [26.7, 5.0], yaw_deg: 90}
  - {id: lib_shelf6, class: bookshelf, at: [26.7, 6.0], yaw_deg: 90}
  - {id: lib_table1, class: table, at: [21.0, 6.0]}
  - {id: lib_table2, class: table, at: [21.0, 9.0]}
  - {id: lib_chair1, class: chair, at: [21.0, 5.1]}
  - {id: lib_chair2, class: chair, at: [21.0, 9.9]}
  - {id: lib_book1, class: book, on: lib_table1}
  - {id: lib_globe, class: globe, on: lib_table2}
  # --- classroom 3 ---
  - {id: c3_whiteboard, class: whiteboard, at: [35.9, 6.0], on: wall}
  - {id: c3_teacher_desk, class: desk, at: [34.5, 6.0], yaw_deg: 90}
  - {id: c3_marker, class: marker, on: c3_teacher_desk}
  - {id: c3_desk1, class: desk, at: [29.5, 3.0], yaw_deg: 90}
  - {id: c3_desk2, class: desk, at: [29.5, 6.0], yaw_deg: 90}
  - {id: c3_desk3, class: desk, at: [29.5, 9.0], yaw_deg: 90}
  - {id: c3_desk4, class: desk, at: [32.0, 3.0], yaw_deg: 90}
  - {id: c3_desk5, class: desk, at: [32.0, 9.0], yaw_deg: 90}
  - {id: c3_chair1, class: chair, at: [28.7, 3.0]}
  - {id: c3_chair2, class: chair, at: [28.7, 6.0]}
  - {id: c3_chair3, class: chair, at: [28.7, 9.0]}
  - {id: c3_screen, class: projector screen, at: [31.5, 0.1], on: wall}
  # --- classroom 5 ---
  - {id: c5_whiteboard, class: whiteboard, at: [28.9, 22.0], on: wall}
  - {id: c5_teacher_desk, class: desk, at: [27.0, 22.0], yaw_deg: 90}
  - {id: c5_book, class: book, on: c5_teacher_desk}
  - {id: c5_desk1, class: desk, at: [22.5, 19.0], yaw_deg: 90}
  - {id: c5_desk2, class: desk, at: [22.5, 22.0], yaw_deg: 90}
  - {id: c5_desk3, class: desk, at: [22.5, 25.0], yaw_deg: 90}
  - {id: c5_desk4, class: desk, at: [25.0, 19.0], yaw_deg: 90}
  - {id: c5_desk5, class: desk, at: [25.0, 25.0], yaw_deg: 90}
  - {id: c5_chair1, class: chair, at: [21.7, 19.0]}
  - {id: c5_chair2, class: chair, at: [21.7, 22.0]}
  - {id: c5_chair3, class: chair, at: [21.7, 25.0]}
  - {id: c5_cabinet, class: filing cabinet, at: [20.4, 28.0], yaw_deg: 90}
  # --- entrance hall ---
  - {id: hall_desk, class: reception desk, at: [15.0, 24.0]}
  - {id: hall_bench1, class: bench, at: [10.5, 20.0], yaw_deg: 90}
  - {id: hall_bench2, class: bench, at: [19.5, 20.0], yaw_deg: 90}
  - {id: hall_plant1, class: plant, at: [10.6, 28.4]}
  - {id: hall_plant2, class: plant, at: [19.4, 28.4]}
  - {id: hall_fe, class: fire extinguisher, at: [10.1, 16.0], on: wall}
  - {id: hall_exit, class: exit sign, at: [15.0, 28.9], on: wall}
  # --- gym / bathrooms / storage / corridor ---
  - {id: gym_bench1, class: bench, at: [33.0, 28.5]}
  - {id: gym_bench2, class: bench, at: [38.0, 28.5]}
  - {id: gym_locker1, class: locker, at: [46.7, 20.0], yaw_deg: 90}
  - {id: gym_locker2, class: locker, at: [46.7, 20.5], yaw_deg: 90}
  - {id: gym_locker3, class: locker, at: [46.7, 21.0], yaw_deg: 90}
  - {id: gym_trash, class: trash can, at: [29.5, 28.5]}
  - {id: toilet1, class: toilet, at: [37.0, 0.45]}
  - {id: toilet2, class: toilet, at: [39.0, 0.45]}
  - {id: sink1, class: sink, at: [39.65, 8.0], yaw_deg: 90}
  - {id: storage_cab1, class: cabinet, at: [46.7, 3.0], yaw_deg: 90}
  - {id: storage_cab2, class: cabinet, at: [46.7, 5.0], yaw_deg: 90}
  - {id: storage_fcab, class: filing cabinet, at: [41.0, 0.4]}
  - {id: corr_locker1, class: locker, at: [27.0, 14.65]}
  - {id: corr_locker2, class: locker, at: [27.5, 14.65]}
  - {id: corr_locker3, class: locker, at: [28.0, 14.65]}
  - {id: corr_locker4, class: locker, at: [28.5, 14.65]}
  - {id: corr_fe, class: fire extinguisher, at: [36.0, 12.1], on: wall}
  - {id: corr_fountain, class: water fountain, at: [46.7, 13.5], yaw_deg: 90}
  - {id: corr_bin, class: red bin, at: [0.4, 12.4]}
