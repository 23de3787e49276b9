#include "scenes/Textures.h"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

using namespace navbench::scenes;

namespace {
const TextureKind kAll[] = {TextureKind::Wood, TextureKind::Tiles, TextureKind::Carpet, TextureKind::Plaster, TextureKind::Wallpaper,
                            TextureKind::Fabric, TextureKind::Foliage, TextureKind::Painting, TextureKind::Poster, TextureKind::Window};
}

TEST(Textures, DeterministicAndSeedDependent) {
  for (TextureKind k : kAll) {
    SCOPED_TRACE(textureKindName(k));
    const cv::Mat a = makeTexture(k, 7), b = makeTexture(k, 7), c = makeTexture(k, 8);
    ASSERT_EQ(a.type(), CV_8UC3);
    ASSERT_EQ(a.size(), cv::Size(256, 256));
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
    EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 256.0 * 256 * 3);  // mean difference > 1 level
  }
}

TEST(Textures, SurfaceTexturesTileSeamlessly) {
  // The jump across the wrap (last column -> first) is no larger than a typical jump inside.
  for (TextureKind k : {TextureKind::Carpet, TextureKind::Plaster, TextureKind::Fabric, TextureKind::Foliage}) {
    SCOPED_TRACE(textureKindName(k));
    const cv::Mat t = makeTexture(k, 3);
    cv::Mat g;
    cv::cvtColor(t, g, cv::COLOR_RGB2GRAY);
    g.convertTo(g, CV_32F);
    const double wrap = cv::norm(g.col(0), g.col(g.cols - 1), cv::NORM_L1);
    const double inside = cv::norm(g.col(g.cols / 2), g.col(g.cols / 2 - 1), cv::NORM_L1);
    EXPECT_LT(wrap, 3.0 * inside + 256.0 * 4);
  }
}

TEST(Textures, OrbFindsKeypointsInEveryKind) {
  // A 320x240 view filled with the texture at roughly the scale a wall 1.5-2 m
  // away shows it (2 x 1.5 repeats): ORB must find >= 150 keypoints.
  auto orb = cv::ORB::create(500);
  for (TextureKind k : kAll) {
    SCOPED_TRACE(textureKindName(k));
    const cv::Mat t = makeTexture(k, 11);
    cv::Mat tiled, view, grey;
    cv::repeat(t, 2, 2, tiled);
    cv::resize(tiled(cv::Rect(0, 0, 512, 384)), view, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
    cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
    std::vector<cv::KeyPoint> kp;
    orb->detect(grey, kp);
    EXPECT_GE(kp.size(), 150u);
  }
}
