/* The coupling settings of a coupled case (cpl/case.h). */
#include <cpl/case.h>

cpl_settings cpl_case_settings(const mdl_elevator_settings *S)
{
    cpl_settings cs = cpl_settings_default();
    cs.exchange_every = S->exchange_every;
    cs.bucket_material = S->bucket_material;
    cs.bucket_vert = S->bucket_vert, cs.bucket_nv = S->bucket_nv;
    cs.bucket_tri = S->bucket_tri, cs.bucket_nt = S->bucket_nt;
    cs.prescribed_speed_m_s = S->prescribed_speed_m_s;
    cs.borrow_dem = 1;
    cs.wear_buckets = S->wear_buckets; /* the case's `wear:` section */
    cs.wear_k_w = S->wear_k_w, cs.wear_hardness_Pa = S->wear_hardness_Pa;
    if (S->drum_first_part >= 0) {
        cs.drum_part[0] = S->drum_first_part + MDL_DRUM_BOOT;
        cs.drum_part[1] = S->drum_first_part + MDL_DRUM_HEAD;
        /* the belt on the legs: the drums' belt face, as wide as the belt, and deep enough to
         * reach past the casing's divider (twice its distance inside the pitch line) while the
         * span deflects outward, as by up to 13 mm at 1.58 m/s scooping on the 0.125 m rig */
        cs.belt_legs = (cpl_belt_legs){.on = S->belt_legs, .material = S->bucket_material,
                                       .width_m = S->belt_width_m,
                                       .face_m = S->belt_face_m - S->belt_legs_recess_m,
                                       .back_m = S->belt_legs_depth_m};
        /* the belt under each parametric bucket's plate: 25 mm deep behind the rear face
         * (the plate's leading end stands 19.6 mm off the drum on a wrap), the plate's length
         * and the bucket's width; inside the leg parts on the legs */
        if (S->belt_legs && S->parametric_bucket)
            cpl_bucket_backing_box(S->bucket.rear_offset_m, S->bucket.width_m,
                                   S->bucket.height_m, CPL_BUCKET_BACKING_DEPTH_M,
                                   cs.bucket_backing);
    }
    return cs;
}
